"""The guided participant session (session) against the simulated walker as its participant (sim_participant:
the real graph on simulated hardware, a virtual user who walks whatever trial the session starts), with a
scripted experimenter: the whole protocol, an interruption and --resume, a refused calibration, a full disk.
Plus the manifest's bookkeeping without ROS."""
import json
import os
import shutil
import signal
import subprocess
import time

import pytest

SPEED = 2.0  # simulated seconds per wall second
PREFLIGHT = "--ft-rate 100 --duration 1 --camera external"  # one record per simulated 10 ms, on the simulated clock
ONE_TRIAL = ["s", "wait_idle", "e", "-", "k"]
CHECK = ["y", "y", "y", "y"]  # the readiness checklist: consent, spotter, gait belt, e-stop tried
MIN_FREE_MB = 1100  # the session's least floor (rosbag's own is 1 GiB)


def script(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def protocol_script(tasks=3, cc_rating="4", pc_rating="5"):
    # the first trial is redone once (through the tool's own keys), with a reason
    redo = ["s", "wait_idle", "e", "stumbled at the start", "r", "the participant stumbled"]
    return CHECK + redo + ONE_TRIAL * tasks + [cc_rating, "c", "y"] + ONE_TRIAL * tasks + [pc_rating]


# ------------------------------------------------------------------ without ROS

def test_the_plan_is_experiment_1_then_2_each_task_by_repetition():
    from fuzzy_walker import manifest
    p = manifest.plan(["S", "SL"], 2)
    assert [i["id"] for i in p] == ["e1-S-1", "e1-S-2", "e1-SL-1", "e1-SL-2", "e2-S-1", "e2-S-2", "e2-SL-1", "e2-SL-2"]
    assert {i["controller"] for i in p if i["experiment"] == 1} == {"CC"}
    assert {i["controller"] for i in p if i["experiment"] == 2} == {"PC"}
    # counterbalanced: Experiment 1 (CC) only calibrates; Experiment 2 compares the two blocks in the given order
    p = manifest.plan(["S"], 2, "pc-cc")
    assert [(i["id"], i["controller"], i["block"]) for i in p] == [
        ("e1-S-1", "CC", "calibration"), ("e1-S-2", "CC", "calibration"), ("e2-PC-S-1", "PC", "PC"),
        ("e2-PC-S-2", "PC", "PC"), ("e2-CC-S-1", "CC", "CC"), ("e2-CC-S-2", "CC", "CC")]
    assert [i["block"] for i in manifest.plan(["S"], 1, "cc-pc")] == ["calibration", "CC", "PC"]
    with pytest.raises(ValueError):
        manifest.plan(["S"], 1, "random")


def test_redo_abort_and_interruption_bring_a_trial_back_discard_and_keep_settle_it(tmp_path):
    from fuzzy_walker.manifest import Manifest
    m = Manifest.create(str(tmp_path), "P01", "right", ["S", "SL"], 1, {"min_free_mb": 1})

    def attempt(item_id, status):
        item = next(i for i in m.data["plan"] if i["id"] == item_id)
        m.data["attempts"].append(dict(item, attempt=len(m.attempts_of(item_id)) + 1, status=status))
    assert m.next_item()["id"] == "e1-S-1"
    for status in ("redo", "aborted", "recording"):
        attempt("e1-S-1", status)
    assert m.mark_interrupted() == 1 and m.next_item()["id"] == "e1-S-1"
    attempt("e1-S-1", "done")
    attempt("e1-SL-1", "discarded")
    assert m.next_item()["id"] == "e2-S-1"
    assert [a["attempt"] for a in m.kept(1)] == [4]  # the kept attempt only, not the discarded trial
    again = Manifest.load(str(tmp_path))  # what is on disk: saved by mark_interrupted
    assert [a["status"] for a in again.data["attempts"]] == ["redo", "aborted", "interrupted"]


def test_participant_ids_only(tmp_path):
    from fuzzy_walker import session
    with pytest.raises(SystemExit) as e:
        session.main(["--participant", "Jane Doe", "--side", "right", "--out-root", str(tmp_path), "--script", "k"])
    assert e.value.code == 2 and not os.listdir(str(tmp_path))


def test_without_a_terminal_the_keys_come_from_a_script(tmp_path, monkeypatch):
    from fuzzy_walker import session
    import io
    monkeypatch.setattr("sys.stdin", io.StringIO(""))  # not a tty
    with pytest.raises(SystemExit) as e:
        session.main(["--participant", "P01", "--side", "right", "--out-root", str(tmp_path)])
    assert e.value.code == 2 and not os.listdir(str(tmp_path))


def mount_tmpfs(path, size):
    """A small file system of its own, so the disk can really fill up (needs root, as the set-up has)."""
    os.makedirs(path, exist_ok=True)
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%s" % size, "tmpfs", path],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert p.returncode == 0, "cannot mount a tmpfs for the full-disk test (run as root): " + p.stdout
    return path


def test_a_manifest_that_cannot_be_written_keeps_its_previous_version(tmp_path):
    from fuzzy_walker.manifest import Manifest
    from fuzzy_walker.runfolder import RecordingFailed
    d = mount_tmpfs(str(tmp_path / "small"), "64k")
    try:
        m = Manifest.create(d, "P01", "right", ["S"], 1, {"min_free_mb": 1})
        before = open(os.path.join(d, "manifest.json")).read()
        try:  # fill the disk to the last block
            with open(os.path.join(d, "filler"), "wb") as f:
                while True:
                    f.write(b"x" * 4096)
                    f.flush()
        except OSError:
            pass
        m.data["attempts"].append({"id": "e1-S-1", "status": "done", "notes": "y" * 100000})
        with pytest.raises(RecordingFailed):
            m.save()
        assert open(os.path.join(d, "manifest.json")).read() == before
        assert not os.path.exists(os.path.join(d, "manifest.json.tmp"))
    finally:
        subprocess.run(["umount", d])


# ------------------------------------------------------------------ against the simulated walker

def needs_workspace():
    if shutil.which("rosrun") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")


class Participant:
    def __init__(self, folder):
        self.folder = folder
        self.log = open(os.path.join(folder, "participant.log"), "w")
        self.p = subprocess.Popen(["rosrun", "fuzzy_walker", "sim_participant", "--user", "5", "--speed", str(SPEED),
                                   "--out", folder], stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)
        uri = os.path.join(folder, "master_uri")
        t0 = time.monotonic()
        while not os.path.exists(uri):
            if self.p.poll() is not None or time.monotonic() - t0 > 180:
                self.stop()
                pytest.fail("the simulated participant did not come up:\n" + self.output()[-3000:])
            time.sleep(0.5)
        self.env = dict(os.environ, ROS_MASTER_URI=open(uri).read().strip())

    def output(self):
        self.log.flush()
        return open(os.path.join(self.folder, "participant.log")).read()

    def walked(self):
        return self.output().count("sim_participant: walked")

    def stop(self):
        if self.p.poll() is None:
            os.killpg(self.p.pid, signal.SIGINT)  # it stops the graph it started
            try:
                self.p.wait(60)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait()
        self.log.close()


@pytest.fixture(scope="module")
def walker(tmp_path_factory):
    needs_workspace()
    w = Participant(str(tmp_path_factory.mktemp("participant")))
    yield w
    w.stop()


DONE = {}  # participant: the folder of a finished session of this module, for the cohort report


def start_session(walker, root, script_path, *args, preflight=PREFLIGHT, participant="P07"):
    argv = ["rosrun", "fuzzy_walker", "session", "--participant", participant, "--side", "right", "--out-root", str(root),
            "--min-free-mb", str(MIN_FREE_MB), "--preflight", preflight, "--script", script_path] + list(args)
    return subprocess.Popen(argv, env=walker.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def finish(p, timeout=900):
    try:
        out, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
        pytest.fail("the session did not finish in %d s:\n%s" % (timeout, out[-4000:]))
    return p.returncode, out


def folder_of(root):
    (d,) = [os.path.join(str(root), x) for x in os.listdir(str(root))]
    return d


def bag_topics(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info().topics
        events = [json.loads(m.data) for _, m, _ in bag.read_messages(topics=["/session/event"])]
        ctrl = {m.controller for _, m, _ in bag.read_messages(topics=["/controller/state"])}
    return {t: i.message_count for t, i in info.items()}, events, ctrl


@pytest.fixture(scope="module")
def full_session(walker, tmp_path_factory):
    root = tmp_path_factory.mktemp("sessions")
    keys = tmp_path_factory.mktemp("keys") / "keys.txt"
    rc, out = finish(start_session(walker, root, script(keys, protocol_script()),
                                   "--tasks", "S,SL,SR", "--reps", "1"))
    if rc == 0:
        DONE["P07"] = folder_of(root)
    return rc, out, folder_of(root)


def test_a_whole_session_records_calibrates_switches_and_reports(walker, full_session):
    rc, out, d = full_session
    assert rc == 0, out[-5000:]
    m = json.load(open(os.path.join(d, "manifest.json")))
    assert m["phase"] == "done" and m["participant"] == "P07" and m["likert"] == {"CC": 4, "PC": 5}
    redone = m["attempts"][0]
    assert (redone["id"], redone["attempt"], redone["status"]) == ("e1-S-1", 1, "redo")
    assert redone["reason"] == "the participant stumbled" and redone["notes"] == "stumbled at the start"
    assert [(a["id"], a["status"]) for a in m["attempts"][1:]] == [(i["id"], "done") for i in m["plan"]]
    assert m["attempts"][1]["attempt"] == 2
    for needle in ("Next: S (straight 5 m), repetition 1 of 1, conventional controller",
                   "Next: SR (straight 4 m then right turn), repetition 1 of 1, fuzzy controller",
                   "controller in force: fuzzy", "Table I.", "profile written"):
        assert needle in out, needle
    for a in m["attempts"][1:]:
        counts, events, ctrl = bag_topics(os.path.join(d, a["bag"]))
        for t in ("/intent/abduction", "/ft/handle", "/base/odom", "/cmd/safe", "/controller/state", "/safety/state"):
            assert counts.get(t, 0) > 0, (a["bag"], t)
        assert "/body/skeleton" not in counts and "/body/skeleton_raw" not in counts  # privacy: off by default
        assert [e["event"] for e in events] == ["start", "end"]
        assert events[0]["participant"] == "P07" and events[0]["task"] == a["task"]
        assert events[0]["controller"] == a["controller"] and events[0]["repetition"] == a["repetition"]
        # the law in force while recording: the switch went through reconfigure before Experiment 2
        assert ctrl == ({"admittance"} if a["experiment"] == 1 else {"fuzzy"}), (a["bag"], ctrl)
    import yaml
    prof = yaml.safe_load(open(os.path.join(d, "profile.yaml")))
    assert prof["side"] == "right" and prof["torque_source"] == "grip"
    assert m["calibration"]["profile"]["angle_middle_center"] == prof["angle_middle_center"]
    import dynamic_reconfigure.client
    os.environ["ROS_MASTER_URI"] = walker.env["ROS_MASTER_URI"]
    import rospy
    rospy.init_node("session_test", anonymous=True, disable_signals=True)
    cfg = dynamic_reconfigure.client.Client("fuzzy_controller", timeout=30).get_configuration(timeout=30)
    assert cfg["controller"] == "fuzzy" and cfg["torque_source"] == "grip"
    for k in ("angle_low_center", "angle_middle_width", "torque_positive_center"):
        assert abs(cfg[k] - prof[k]) < 1e-6, k
    text = open(os.path.join(d, "report.md")).read()
    for needle in ("Table I.", "Table II.", "Table III.", "Wrist torque", "**Comfort**", "| fuzzy controller | 5 |",
                   "grip torque ft/handle grip_torque", "## Trials",
                   "| e1-S-1 | 1 | CC | redo |"):
        assert needle in text, needle
    for task in ("S", "SL", "SR"):
        for what in ("heading", "torque", "path"):
            assert os.path.getsize(os.path.join(d, "%s_%s.png" % (what, task))) > 5000


def test_the_report_is_written_again_from_the_folder_alone(full_session, tmp_path):
    rc, out, d = full_session
    assert rc == 0
    copy = str(tmp_path / "copy")
    shutil.copytree(d, copy)
    for f in os.listdir(copy):
        if f.endswith((".png", ".md")) or f == "summary.json":
            os.unlink(os.path.join(copy, f))
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:1")  # no graph needed
    p = subprocess.run(["rosrun", "fuzzy_walker", "session", "--report", copy], env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=300)
    assert p.returncode == 0, p.stdout[-3000:]
    assert open(os.path.join(copy, "report.md")).read() == open(os.path.join(d, "report.md")).read()


def headings_and_rows(text):
    """The report's structure: its headings and the first cell of each table row."""
    out = []
    for line in text.splitlines():
        if line.startswith("#"):
            out.append(line)
        elif line.startswith("| ") and not line.startswith("|---"):
            out.append(line.split("|")[1].strip())
    return out


def test_an_interrupted_session_resumes_and_reports_the_same_trials(walker, full_session, tmp_path):
    rc0, _, d0 = full_session
    assert rc0 == 0
    root = tmp_path / "sessions"
    before_walks = walker.walked()
    # Experiment 1's first two trials, then the third is started and the tool killed while the user walks it
    p = start_session(walker, root, script(tmp_path / "part1.txt", CHECK + ONE_TRIAL * 2 + ["s", "wait_idle"]),
                      "--tasks", "S,SL,SR", "--reps", "1", participant="P08")
    t0 = time.monotonic()
    d = None
    while time.monotonic() - t0 < 600:
        if d is None and os.path.isdir(str(root)) and os.listdir(str(root)):
            d = folder_of(root)
        if d and os.path.exists(os.path.join(d, "manifest.json")):
            m = json.load(open(os.path.join(d, "manifest.json")))
            if any(a["id"] == "e1-SR-1" and a["status"] == "recording" for a in m["attempts"]):
                break
        if p.poll() is not None:
            pytest.fail("the session ended before the third trial:\n" + p.communicate()[0][-4000:])
        time.sleep(0.2)
    else:
        p.kill()
        pytest.fail("the third trial never started")
    time.sleep(3.0)  # mid-walk
    earlier = {a["bag"]: os.path.getsize(os.path.join(d, a["bag"])) for a in m["attempts"] if a["status"] == "done"}
    assert len(earlier) == 2
    p.kill()  # SIGKILL: no chance to clean up, as in a crash
    p.communicate()
    t0 = time.monotonic()
    while walker.walked() < before_walks + 3 and time.monotonic() - t0 < 120:  # the user finishes the walk
        time.sleep(0.5)
    bag3 = os.path.join(d, "bags", "e1-SR-1_a1.bag")
    t0 = time.monotonic()  # the recorder, told by its dead parent, closes the interrupted trial's bag
    while not os.path.isfile(bag3) and time.monotonic() - t0 < 30:
        time.sleep(0.2)
    assert os.path.isfile(bag3), os.listdir(os.path.join(d, "bags"))
    assert not any(a.endswith(".active") for a in os.listdir(os.path.join(d, "bags")))
    rest = CHECK + ONE_TRIAL + ["4", "c", "y"] + ONE_TRIAL * 3 + ["5"]
    argv = ["rosrun", "fuzzy_walker", "session", "--resume", d, "--script", script(tmp_path / "part2.txt", rest)]
    p2 = subprocess.Popen(argv, env=walker.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    rc, out = finish(p2)
    assert rc == 0, out[-5000:]
    assert "1 interrupted trial(s) marked" in out
    m = json.load(open(os.path.join(d, "manifest.json")))
    assert [(a["id"], a["attempt"], a["status"]) for a in m["attempts"] if a["id"] == "e1-SR-1"] == [
        ("e1-SR-1", 1, "interrupted"), ("e1-SR-1", 2, "done")]
    for bag, size in earlier.items():  # the earlier trials are untouched and readable
        assert os.path.getsize(os.path.join(d, bag)) == size
        counts, events, _ = bag_topics(os.path.join(d, bag))
        assert counts["/ft/handle"] > 0 and [e["event"] for e in events] == ["start", "end"]
    s0 = json.load(open(os.path.join(d0, "summary.json")))
    s1 = json.load(open(os.path.join(d, "summary.json")))
    assert [t[0] for t in s1["trials"]] == [t[0] for t in s0["trials"]]  # exactly the same trials
    r0 = open(os.path.join(d0, "report.md")).read()
    r1 = open(os.path.join(d, "report.md")).read().replace("P08", "P07")  # the same structure, another id
    DONE["P08"] = d
    # the analysis's tables and the ratings: up to the attempts, the sittings' records (which differ) after them
    analysed = lambda text: headings_and_rows(text.split("## Trials")[0])  # noqa: E731
    assert analysed(r1) == analysed(r0)
    # the resumed Experiment 2 ran under the fuzzy law, as the uninterrupted one did
    for a in m["attempts"]:
        if a["experiment"] == 2 and a["status"] == "done":
            assert bag_topics(os.path.join(d, a["bag"]))[2] == {"fuzzy"}, a["bag"]
    # The figures. CC: the same law and parameters in both runs, so the cells differ by the simulation's
    # trial-to-trial spread. PC: each run steers with the calibration of its own Experiment 1, and the resumed
    # one's has a re-walked trial, so those cells carry that calibration's difference too; what must hold there
    # is the fuzzy law's effect, below the conventional controller's torque in every task.
    for key in ("S-CC", "S-PC", "R-CC", "R-PC", "L-CC", "L-PC"):
        print("Table III |tau| %s: %.3f uninterrupted, %.3f resumed" % (key, s0["table3"][key]["abs"], s1["table3"][key]["abs"]))
    for task in ("S", "R", "L"):
        cc0, cc1 = s0["table3"][task + "-CC"]["abs"], s1["table3"][task + "-CC"]["abs"]
        assert abs(cc0 - cc1) <= TABLE3_SPREAD, task + "-CC"
        for s in (s0, s1):
            assert s["table3"][task + "-PC"]["abs"] < s["table3"][task + "-CC"]["abs"], task


# [MB] left above the floor: room for one trial's bag (a few MB: ft/handle at the simulated sensor's 100 Hz, the
# odometry, the states), not for three
DISK_MARGIN_MB = 4
# [N m] of mean |wrist torque| between the CC cells of two runs of the same short session: the simulation's
# trial-to-trial spread, with room for a busy machine
TABLE3_SPREAD = 0.25


def test_no_trial_starts_while_preflight_fails(walker, tmp_path):
    """preflight expecting 50 times the sensor's record rate fails: the start key does not start the trial."""
    root = tmp_path / "sessions"
    rc, out = finish(start_session(walker, root, script(tmp_path / "keys.txt", CHECK + ["s", "q"]), "--tasks", "S", "--reps",
                                   "1", preflight="--ft-rate 5000 --duration 0.5 --camera external"))
    assert rc == 0, out[-3000:]  # the experimenter quit
    assert "the trial cannot start while preflight fails" in out and "FAIL  F/T rate" in out
    assert "RECORDING" not in out
    d = folder_of(root)
    assert json.load(open(os.path.join(d, "manifest.json")))["attempts"] == []
    assert os.listdir(os.path.join(d, "bags")) == []


def test_a_refused_calibration_stops_before_experiment_2_with_the_reason(walker, tmp_path):
    root = tmp_path / "sessions"
    # the experimenter ends the session there (n): not resumable
    rc, out = finish(start_session(walker, root, script(tmp_path / "keys.txt", CHECK + ONE_TRIAL + ["3", "c", "n"]),
                                   "--tasks", "S", "--reps", "1"))
    assert rc == 3, out[-4000:]
    assert "the calibration is refused" in out and "ended without Experiment 2" in out
    assert "a direction has no samples" in out  # only straight walking: no turns to separate
    d = folder_of(root)
    m = json.load(open(os.path.join(d, "manifest.json")))
    assert m["phase"] == "refused" and "no samples" in m["refusal"]
    assert [a["experiment"] for a in m["attempts"]] == [1]
    assert not os.path.exists(os.path.join(d, "profile.yaml"))


def test_a_disk_that_fills_up_stops_cleanly_with_everything_readable(walker, tmp_path):
    root = mount_tmpfs(str(tmp_path / "disk"), "1200m")
    try:
        # leave the floor plus DISK_MARGIN_MB: the first trial fits, a later one crosses it
        st = os.statvfs(root)
        filler = st.f_bavail * st.f_frsize - (MIN_FREE_MB + DISK_MARGIN_MB) * 1000 * 1000
        subprocess.run(["fallocate", "-l", str(filler), os.path.join(root, "filler")], check=True)
        rc, out = finish(start_session(walker, os.path.join(root, "sessions"), script(tmp_path / "keys.txt",
                                                                                     CHECK + ONE_TRIAL * 3),
                                       "--tasks", "S,SL,SR", "--reps", "1"))
        assert rc == 4, out[-4000:]
        assert "left on the disk" in out or "free in" in out, out[-3000:]
        d = folder_of(os.path.join(root, "sessions"))
        m = json.load(open(os.path.join(d, "manifest.json")))  # readable
        statuses = [a["status"] for a in m["attempts"]]
        print("attempts on the filling disk:", statuses)
        assert statuses[0] == "done" and statuses[-1] == "failed", statuses
        for a in m["attempts"]:
            counts, events, _ = bag_topics(os.path.join(d, a["bag"]))  # every bag written is readable
            assert counts.get("/ft/handle", 0) > 0 and events[0]["event"] == "start"
    finally:
        subprocess.run(["umount", root])


# ------------------------------------------------------------------ the protocol bends (issue 35)

# [m/s^2] the simulated base's own braking (SimRangerBase ~max_decel, doc/safety.md): after the e-stop's zero
# command the base comes to rest in v / BASE_DECEL; the supervisor's e-stop acts within 0.020 s and its rostests
# allow 100 ms more; STOP_SLACK [s, simulated] is the key's service call to the supervisor on a busy host (at
# SPEED 2, 0.25 s of wall time)
BASE_DECEL = 4.0
ESTOP_DETECT = 0.12
STOP_SLACK = 0.5


def estop_time(v0):
    """[s] the e-stop's time to stop the simulated base from v0 [m/s]."""
    return abs(v0) / BASE_DECEL + ESTOP_DETECT


def stop_in_bag(path):
    """From an aborted attempt's bag: the stop mark's stamp, the speed then, and when the base came to rest."""
    import rosbag
    with rosbag.Bag(path) as bag:
        marks = [json.loads(m.data) for _, m, _ in bag.read_messages(topics=["/session/event"])]
        odom = [(m.header.stamp.to_sec(), m.twist.twist.linear.x) for _, m, _ in bag.read_messages(topics=["/base/odom"])]
    (stop,) = [e for e in marks if e["event"] == "stop"]
    t0 = stop["stamp"]
    before = [v for t, v in odom if t <= t0]
    after = [(t, v) for t, v in odom if t > t0]
    rest = next(t for t, v in after if abs(v) < 0.01)
    later = [abs(v) for t, v in after if t >= rest]
    return t0, before[-1], rest - t0, max(later), marks


def call_command(walker, text):
    p = subprocess.run(["rosrun", "fuzzy_walker", "session", "--command", text], env=walker.env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
    return p.returncode, p.stdout


def wait_manifest(d, pred, p, what, timeout=300):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        path = os.path.join(d, "manifest.json")
        if os.path.exists(path):
            m = json.load(open(path))
            if pred(m):
                return m
        if p is not None and p.poll() is not None:
            pytest.fail("the session ended before %s:\n%s" % (what, p.communicate()[0][-4000:]))
        time.sleep(0.2)
    pytest.fail("never: " + what)


def wait_walks(walker, text, n, timeout=180):
    t0 = time.monotonic()
    while walker.output().count(text) < n and time.monotonic() - t0 < timeout:
        time.sleep(0.5)
    assert walker.output().count(text) >= n, walker.output()[-2000:]


def test_stop_event_kill_block_end_rest_refusal_more_trials_and_trim(walker, tmp_path):
    """One session through the protocol's bends: a stop mid-walk (the base at rest within the e-stop's time),
    an adverse event from a second terminal mid-walk that survives a SIGKILL of the tool, a key event, an early
    end of Experiment 1, a declined rating, a rest with its Borg rating, a refused calibration answered with more
    Experiment-1 trials, a rest after --rest-every trials, and a resume that trims Experiment 2."""
    root = tmp_path / "sessions"
    stops0 = walker.output().count("sim_participant: stopped")
    part1 = CHECK + ["s", "wait_moving", "a", "-", "checking the stop",   # attempt 1: stopped mid-walk
                     "s", "wait_moving", "remote"]     # attempt 2: killed before its end
    p = start_session(walker, root, script(tmp_path / "part1.txt", part1), "--tasks", "S,SL,SR", "--reps", "1",
                      participant="P09")
    t0 = time.monotonic()
    while not (os.path.isdir(str(root)) and os.listdir(str(root))) and time.monotonic() - t0 < 120:
        time.sleep(0.2)
    d = folder_of(root)
    wait_manifest(d, lambda m: len(m["attempts"]) == 2 and m["attempts"][1]["status"] == "recording", p,
                  "the second attempt")
    walks0 = walker.walked()  # the stopped attempt is not a walk; the second one's walk comes after this
    for _ in range(20):  # the service comes up with the session's node; the script waits on `remote`
        rc, out = call_command(walker, "event near-fall moderate the spotter steadied the participant")
        if rc == 0:
            break
        time.sleep(0.5)
    assert rc == 0 and "event recorded" in out, out
    rc_bad, out_bad = call_command(walker, "event tripped badly")
    assert rc_bad == 2 and "TYPE one of" in out_bad  # bad input: refused, said why
    m = json.load(open(os.path.join(d, "manifest.json")))  # on disk at once
    (ev,) = m["events"]
    assert (ev["type"], ev["severity"], ev["trial"], ev["source"]) == ("near-fall", "moderate", "e1-S-1", "remote")
    p.kill()  # SIGKILL mid-trial
    p.communicate()
    wait_walks(walker, "sim_participant: walked", walks0 + 1)
    bag2 = os.path.join(d, "bags", "e1-S-1_a2.bag")
    t0 = time.monotonic()
    while not os.path.isfile(bag2) and time.monotonic() - t0 < 30:
        time.sleep(0.2)
    _, marks, _ = bag_topics(bag2)
    assert [e["event"] for e in marks][:2] == ["start", "adverse"], marks  # the recorder kept it too
    assert json.load(open(os.path.join(d, "manifest.json")))["events"] == m["events"]  # survived the kill

    # the stop: the base at rest within the e-stop's time after the key, though the user pushed on for 2 s
    assert walker.output().count("sim_participant: stopped") == stops0 + 1
    stamp, v0, took, after, _ = stop_in_bag(os.path.join(d, "bags", "e1-S-1_a1.bag"))
    print("stop key at %.2f s, %.2f m/s: base at rest %.3f s later (e-stop's time %.3f s)" % (stamp, v0, took,
                                                                                              estop_time(v0)))
    assert v0 > 0.15 and took <= estop_time(v0) + STOP_SLACK and after < 0.02

    part2 = CHECK + ["s", "wait_moving", "v", "3", "1", "wait_idle", "e", "paused, then carried on", "-", "k",
                     "x", "the participant is tired",                     # Experiment 1 ends early
                     "declined the participant preferred not to rate", "r", "c", "4",  # rating, rest, Borg
                     "m"] + ONE_TRIAL * 2 + ["c"] + ONE_TRIAL + ["y", "q"]  # more trials, a rest offered, q
    rc, out = finish(subprocess.Popen(["rosrun", "fuzzy_walker", "session", "--resume", d, "--rest-every", "2",
                                       "--script", script(tmp_path / "part2.txt", part2)], env=walker.env,
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
    assert rc == 0, out[-5000:]
    assert "1 interrupted trial(s) marked" in out and "the calibration is refused" in out
    assert "added e1-S-2, e1-SL-2, e1-SR-2" in out
    part3 = CHECK + ONE_TRIAL + ["5"]
    rc, out = finish(subprocess.Popen(["rosrun", "fuzzy_walker", "session", "--resume", d, "--tasks", "S", "--reps",
                                       "1", "--script", script(tmp_path / "part3.txt", part3)], env=walker.env,
                                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
    assert rc == 0, out[-5000:]
    assert "the plan trimmed: 2 trial(s) skipped" in out
    m = json.load(open(os.path.join(d, "manifest.json")))
    got = [(a["id"], a["status"]) for a in m["attempts"]]
    assert got == [("e1-S-1", "aborted"), ("e1-S-1", "interrupted"), ("e1-S-1", "done"), ("e1-SL-1", "skipped"),
                   ("e1-SR-1", "skipped"), ("e1-S-2", "done"), ("e1-SL-2", "done"), ("e1-SR-2", "done"),
                   ("e2-SL-1", "skipped"), ("e2-SR-1", "skipped"), ("e2-S-1", "done")], got
    assert m["attempts"][0]["stopped"] == stamp and m["attempts"][0]["reason"] == "checking the stop"
    assert m["attempts"][3]["reason"] == "block ended early: the participant is tired"
    assert m["phase"] == "done" and len(m["refusals"]) == 1
    assert m["likert"] == {"CC": {"status": "declined", "reason": "the participant preferred not to rate"}, "PC": 5}
    assert [(r["why"], r["borg"]) for r in m["rests"]] == [("between the blocks", 4.0)]
    assert [e["type"] for e in m["events"]] == ["near-fall", "pain"]
    assert m["events"][1]["action"] == "paused, then carried on" and m["events"][1]["trial"] == "e1-S-1"
    assert len(m["checklists"]) == 3 and all(c["consent"] and c["estop_tried"] for c in m["checklists"])
    assert m["graphs"][0]["launch"][:2] == ["fuzzy_walker", "sim_trial.launch"], m["graphs"][0]
    assert m["graphs"][0]["walker_file"]["copy"] == "walker.yaml" and os.path.isfile(os.path.join(d, "walker.yaml"))
    text = open(os.path.join(d, "report.md")).read()
    for needle in ("## Adverse events", "near-fall", "| e1-SL-1 | 1 | CC | skipped |", "declined (the participant",
                   "## Rests", "Borg", "## Limitations", "always before", "Software", "per trial"):
        assert needle in text, needle
    DONE["P09"] = d


def test_a_counterbalanced_session_calibrates_then_runs_pc_before_cc(walker, tmp_path):
    """--order pc-cc: Experiment 1 (CC) calibrates; Experiment 2 runs the PC block, its rating and a rest, then
    the CC block with the conventional law back in force; the report compares those two blocks only."""
    root = tmp_path / "sessions"
    keys = CHECK + ONE_TRIAL * 3 + ["c", "y"] + ONE_TRIAL * 3 + ["4", "c"] + ONE_TRIAL * 3 + ["3"]
    rc, out = finish(start_session(walker, root, script(tmp_path / "keys.txt", keys), "--tasks", "S,SL,SR", "--reps",
                                   "1", "--order", "pc-cc", participant="P10"))
    assert rc == 0, out[-5000:]
    d = folder_of(root)
    m = json.load(open(os.path.join(d, "manifest.json")))
    assert m["order"] == "pc-cc" and m["likert"] == {"PC": 4, "CC": 3}
    assert [(a["id"], a["status"]) for a in m["attempts"]] == [(i["id"], "done") for i in m["plan"]]
    assert [a["id"] for a in m["attempts"]][3:5] == ["e2-PC-S-1", "e2-PC-SL-1"]
    assert m["rests"] == [] and m["block_rests"] == ["calibration", "PC"]  # both rests offered, declined
    for a in m["attempts"]:
        _, events, ctrl = bag_topics(os.path.join(d, a["bag"]))
        assert ctrl == ({"fuzzy"} if a["controller"] == "PC" else {"admittance"}), (a["bag"], ctrl)
        assert events[0]["controller"] == a["controller"]
        assert (a["profile"] is not None) == (a["controller"] == "PC")
    assert "[Experiment 2, PC block, trial 1 of 3]" in out and "[Experiment 2, CC block, trial 3 of 3]" in out
    text = open(os.path.join(d, "report.md")).read()
    for needle in ("Experiment 2: the fuzzy controller against the conventional one (order pc-cc)",
                   "Order pc-cc: Experiment 1 (CC) calibrated the profile and is not compared",
                   "| e2-CC-SR-1 | 1 | CC | done |", "| conventional controller | 3 |"):
        assert needle in text, needle
    # the comparison is Experiment 2's CC block: Table III counts one CC trial per task, not the calibration's too
    from fuzzy_walker import report
    s = report.session_data(d)
    assert {c: sorted(t) for c, t in s["trials"].items()} == {c: [(t, 1) for t in ("S", "SL", "SR")]
                                                               for c in ("CC", "PC")}
    assert len(s["exp1_series"]) == 3  # the calibration still read the three Experiment-1 trials


def test_the_cohort_report_over_three_sessions_and_the_csv_export(tmp_path):
    """The three sessions this module ran (the whole protocol, the resumed one, the one through the bends)."""
    if len(DONE) < 3:
        pytest.fail("needs the three sessions of the tests above (%s finished)" % sorted(DONE))
    out = str(tmp_path / "cohort")
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:1")  # from the folders alone
    argv = ["rosrun", "fuzzy_walker", "session", "--cohort"] + [DONE[p] for p in ("P07", "P08", "P09")]
    p = subprocess.run(argv + ["--out", out], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout[-3000:]
    text = open(os.path.join(out, "cohort.md")).read()
    for needle in ("# Cohort of 3 participants", "Table I.", "Table II.", "Table III.", "| P07 |", "| P08 |",
                   "| P09 |", "Wilcoxon", "|τ| L (SL)", "declined (the participant preferred not to rate)",
                   "Adverse events: 2", "order effect"):
        assert needle in text, needle
    c = json.load(open(os.path.join(out, "cohort.json")))
    from scipy import stats
    s = c["figures"]["abs_S"]  # S walked under both controllers by all three
    assert len(s["CC"]) == 3 and s["wilcoxon"]["n"] == 3
    assert abs(s["wilcoxon"]["p"] - stats.wilcoxon(s["PC"], s["CC"]).pvalue) < 1e-12
    for pid in ("P07", "P08", "P09"):  # the per-participant figures are each session's own report's
        t3 = json.load(open(os.path.join(DONE[pid], "summary.json")))["table3"]
        assert abs(c["figures"]["abs_S"]["CC"][["P07", "P08", "P09"].index(pid)] - t3["S-CC"]["abs"]) < 1e-9
    import csv as csvmod
    m = json.load(open(os.path.join(DONE["P09"], "manifest.json")))
    kept = [a for a in m["attempts"] if a["status"] == "done"]
    trial = os.path.join(out, "csv", "P09", "%s_a%d" % (kept[0]["id"], kept[0]["attempt"]))
    rows = list(csvmod.DictReader(open(os.path.join(trial, "ft_handle.csv"))))
    assert len(rows) > 100 and {"time", "grip_torque", "push_force"} <= set(rows[0])
    assert sorted(os.listdir(os.path.join(out, "csv"))) == ["P07", "P08", "P09"]
    assert len(os.listdir(os.path.join(out, "csv", "P09"))) == len(kept)
    # a participant twice is refused
    p = subprocess.run(["rosrun", "fuzzy_walker", "session", "--cohort", DONE["P07"], DONE["P07"], "--out", out],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    assert p.returncode == 2 and "appears twice" in p.stdout


# ------------------------------------------------------------------ keys, status line, ids (without ROS)

def test_presenter_codes_as_a_terminal_delivers_them(monkeypatch):
    """Escape sequences through a pty, read as TerminalKeys reads them, and what each stands for at a prompt."""
    import pty
    import sys
    from fuzzy_walker import keys
    import tty
    master, slave = pty.openpty()
    tty.setcbreak(slave)  # as choose() sets the terminal: each key as it comes
    monkeypatch.setattr(sys, "stdin", os.fdopen(slave, "r"))
    tk = keys.TerminalKeys.__new__(keys.TerminalKeys)  # the reader alone, without the status bar's thread
    for code, start, recording, keep in (("\x1b[6~", "s", "e", "k"), ("\x1b[15~", "s", None, None),
                                         ("\x1b[15;2~", "s", None, None), ("\x1b[5~", None, None, "r"),
                                         ("\x1b", None, "a", None), ("b", None, "a", None), (".", None, "a", None),
                                         (" ", None, "a", None), ("S", "s", None, None)):
        os.write(master, code.encode())
        got = tk._read(1.0)
        assert got == code
        assert (keys.translate(got, "sxvq"), keys.translate(got, "eav"), keys.translate(got, "krd")) == \
            (start, recording, keep), repr(code)
    assert all(keys.is_stop(c) for c in ("a", " ", "\x1b", "b", ".")) and not keys.is_stop("\x1b[6~")
    os.close(master)


def test_esc_stops_at_a_text_prompt_too_and_the_typing_goes_on(monkeypatch, capsys):
    """A text prompt through a pty: letters and space are text there, Esc (and the presenter's Esc) stops the
    walker and the line goes on; Backspace erases; other escape sequences (Page Down) are dropped; UTF-8 kept."""
    import pty
    import sys
    from fuzzy_walker import keys
    master, slave = pty.openpty()
    monkeypatch.setattr(sys, "stdin", os.fdopen(slave, "r"))
    stops = []
    tk = keys.TerminalKeys.__new__(keys.TerminalKeys)  # the reader alone, without the status bar's thread
    tk.on_stop = stops.append

    def type_in():  # a key pressed alone arrives alone: Esc, then a pause longer than an escape sequence's
        for part in ("a bx\x7f", "\x1b", "\x1b[6~c äb.\r"):
            time.sleep(0.3)  # the first after text() has set the terminal as it reads it
            os.write(master, part.encode())
    import threading
    typist = threading.Thread(target=type_in)
    typist.start()
    assert tk.text("notes:") == "a bc äb." and stops == ["key"]
    typist.join()
    assert capsys.readouterr().out.startswith("notes: a bx\b \bc äb.")
    os.close(master)


def test_a_stop_key_stops_before_it_returns_and_pushed_keys_too(tmp_path):
    from fuzzy_walker import keys
    calls = []
    path = tmp_path / "k.txt"
    path.write_text("a\nremote\n")
    sk = keys.ScriptKeys(str(path), lambda: "status", None, None, on_stop=lambda source: calls.append(source))
    assert sk.choose("p", "eav") == "a" and calls == ["key"]
    sk.push(" ")  # a presenter's space from the second terminal
    assert calls == ["key", "remote"] and sk.choose("p", "eav") == "a"
    sk.push("e")
    assert sk.choose("p", "eav") == "e"


def test_the_status_line_fits_80_columns():
    from types import SimpleNamespace
    from fuzzy_walker import walker_client
    mon = walker_client.WalkerMonitor.__new__(walker_client.WalkerMonitor)
    mon.side, mon.trial_start = "right", time.monotonic() - 1234
    worst = {"abduction": SimpleNamespace(valid=False, angle_deg=0.0),
             "safety": SimpleNamespace(rule="contact_doubtful", estop=False, armed=False),
             "odom": (-0.61, 0.0), "battery": 25.3, "ft": False, "base": False, "controller": "admittance"}
    mon.get = lambda key, max_age=1.0: worst.get(key)
    line = mon.status()
    assert len(line) < 80, line
    assert line == "disarmed contact_doubtful -0.61m/s 25.3V FT:FAIL cam:noarm t:1234s side:right"
    worst["safety"] = SimpleNamespace(rule="estop", estop=True, armed=False)
    assert mon.status().startswith("ESTOP -0.61m/s")
    worst["safety"] = SimpleNamespace(rule="ok", estop=False, armed=True)
    mon.trial_start = None
    assert mon.status().startswith("ARMED ok -0.61m/s") and " t:- " in mon.status()


def test_the_site_id_pattern_refuses_a_name(tmp_path):
    from fuzzy_walker import session
    for pid in ("JaneDoe", "P7", "P123"):
        with pytest.raises(SystemExit) as e:
            session.main(["--participant", pid, "--id-pattern", r"P\d\d", "--out-root", str(tmp_path),
                          "--script", "k"])
        assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        session.main(["--participant", "P07", "--id-pattern", "P(", "--out-root", str(tmp_path), "--script", "k"])
    assert e.value.code == 2 and not os.listdir(str(tmp_path))


def test_block_end_trim_and_more_trials_in_the_manifest(tmp_path):
    from fuzzy_walker.manifest import Manifest
    m = Manifest.create(str(tmp_path), "P01", "right", ["S", "SL"], 2, {"min_free_mb": 1})
    assert m.skip_rest_of("CC", "tired") == 4 and m.next_item()["id"] == "e2-S-1"
    new = m.add_repetition(1)
    assert [i["id"] for i in new] == ["e1-S-3", "e1-SL-3"] and m.next_item()["id"] == "e1-S-3"
    assert [i["id"] for i in m.data["plan"]][4:6] == ["e1-S-3", "e1-SL-3"]  # after Experiment 1's others
    assert m.trim(["S"], 1, "trimmed") == 4  # e1-SL-3, e2-S-2, e2-SL-1, e2-SL-2
    assert [i["id"] for i in m.data["plan"] if not m.settled(i)] == ["e1-S-3", "e2-S-1"]
    again = Manifest.load(str(tmp_path))
    assert [a["status"] for a in again.data["attempts"]] == ["skipped"] * 8 and again.data["events"] == []
    # a counterbalanced order: a block is one controller's part of Experiment 2; the calibration is not compared
    (tmp_path / "c").mkdir()
    c = Manifest.create(str(tmp_path / "c"), "P02", "right", ["S"], 1, {"min_free_mb": 1}, "cc-pc")
    assert c.blocks() == ["calibration", "CC", "PC"]
    assert c.skip_rest_of("CC", "tired") == 1 and [i["id"] for i in c.data["plan"] if not c.settled(i)] == \
        ["e1-S-1", "e2-PC-S-1"]
    assert [i["id"] for i in c.add_repetition(1)] == ["e1-S-2"] and c.data["plan"][1]["block"] == "calibration"
    assert not c.compared(c.data["plan"][0]) and c.compared(c.data["plan"][2])
    legacy = {"id": "e2-S-1", "experiment": 2, "controller": "PC"}  # a manifest from before the orders
    assert manifest_block(legacy) == "PC" and m.compared(legacy) and Manifest.load(str(tmp_path)).data["order"] == \
        "paper"


def manifest_block(item):
    from fuzzy_walker.manifest import block_of
    return block_of(item)


def test_the_cohort_report_names_the_orders():
    from fuzzy_walker import cohort
    from types import SimpleNamespace

    def session(order):
        return {"manifest": SimpleNamespace(data={} if order is None else {"order": order})}
    assert "fixed in every session" in cohort.order_text([session(None), session("paper")])
    assert cohort.order_text([session("cc-pc"), session("pc-cc")]) == \
        "Orders: cc-pc 1, pc-cc 1. Counterbalanced: as many CC-first as PC-first participants."
    assert "Not counterbalanced" in cohort.order_text([session("cc-pc"), session("pc-cc"), session("pc-cc")])
    assert "Not counterbalanced" in cohort.order_text([session("paper"), session("pc-cc")])


def test_per_trial_and_cross_participant_tests_are_scipys():
    from scipy import stats
    import numpy as np
    from fuzzy_walker import cohort, protocol_report
    a, b = np.array([30.0, 28.0, 33.0, 31.0]), np.array([24.0, 25.0, 23.5, 26.0])
    e = protocol_report.paired_tests(a, b)
    assert e["n"] == 4 and e["df"] == 3 and abs(e["p_t"] - stats.ttest_rel(a, b).pvalue) < 1e-12
    assert abs(e["p_w"] - stats.wilcoxon(a, b).pvalue) < 1e-12 and abs(e["diff_mean"] - 5.875) < 1e-12
    assert protocol_report.paired_tests(a[:1], b[:1]) == {"n": 1}
    assert "a test needs two" in protocol_report.format_test({"n": 1})
    w = cohort.wilcoxon([0.2, 0.3, 0.25, float("nan")], [0.6, 0.5, 0.7, 0.4])
    assert w["n"] == 3 and abs(w["p"] - stats.wilcoxon([0.2, 0.3, 0.25], [0.6, 0.5, 0.7]).pvalue) < 1e-12
    assert cohort.wilcoxon([0.2], [0.6]) is None


def test_the_terminal_mode_in_tmux_at_80_columns_with_presenter_keys_and_sighup(walker, tmp_path):
    """The tool as a lab runs it: a terminal of 80 columns (tmux), no --side (the graph's), a site id pattern,
    the presenter's F5 to start, its b to stop mid-walk, Page Down to start again; the status line on the last
    row, whole, during the walk and the text prompts; then the terminal closes mid-trial (SIGHUP): the walker is
    disarmed and the attempt marked."""
    if shutil.which("tmux") is None:
        pytest.fail("tmux is missing: scripts/setup.sh installs it")
    import re
    sock = str(tmp_path / "tmux.sock")
    root = tmp_path / "sessions"
    tmux = ["tmux", "-S", sock]
    cmd = ("rosrun fuzzy_walker session --participant P10 --id-pattern 'P[0-9][0-9]' --tasks S --reps 1 "
           "--out-root %s --min-free-mb %d --preflight '%s' 2>%s; sleep 600" % (root, MIN_FREE_MB, PREFLIGHT,
                                                                     tmp_path / "session.err"))
    subprocess.run(tmux + ["new-session", "-d", "-x", "80", "-y", "30", "-s", "fw", cmd], env=walker.env, check=True)

    def screen():
        return subprocess.run(tmux + ["capture-pane", "-p", "-t", "fw"], stdout=subprocess.PIPE, text=True).stdout

    def wait_for(pred, what, timeout=180):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            s = screen()
            if pred(s):
                return s
            time.sleep(0.2)
        pytest.fail("never on the screen: %s\n%s" % (what, screen()))

    def status(s):
        return s.rstrip("\n").split("\n")[-1]

    def newest(s):  # the newest line above the status row
        return ([line for line in s.rstrip("\n").split("\n")[:-1] if line.strip()] or [""])[-1]

    def keys(*k):
        subprocess.run(tmux + ["send-keys", "-t", "fw"] + list(k), check=True)
    try:
        stops0 = walker.output().count("sim_participant: stopped")
        for q in ("consent is recorded", "spotter is present", "gait belt is on", "e-stop was tried"):
            wait_for(lambda s: q in newest(s), q)
            keys("y")
        wait_for(lambda s: "[s] start the trial" in s, "the start prompt")
        keys("F5")
        wait_for(lambda s: "RECORDING e1-S-1 -> bags/e1-S-1_a1.bag" in s, "the recording")

        def moving(s):
            v = re.search(r"([+-]\d\.\d\d)m/s", status(s))
            return status(s).startswith("ARMED") and v and float(v.group(1)) > 0.2
        shot = wait_for(moving, "the walker moving")
        assert status(shot).endswith("side:right") and len(status(shot)) < 80, status(shot)  # whole, not wrapped
        assert all(len(line) <= 80 for line in shot.split("\n"))
        print("---- the screen mid-walk ----\n" + shot)
        (tmp_path / "screen_walking.txt").write_text(shot)
        keys("b")  # the presenter's black-screen key: stop
        s = wait_for(lambda s: "notes (no names" in s, "the notes prompt")
        assert "STOP (key): walker disarmed" in s
        s = wait_for(lambda s: status(s).startswith("disarmed"), "the status line during the text prompt")
        print("---- the screen at the notes prompt ----\n" + s)
        (tmp_path / "screen_prompt.txt").write_text(s)
        keys("Enter")
        wait_for(lambda s: "why was it stopped" in s, "the reason prompt")
        keys("checked the presenter's stop", "Enter")
        wait_for(lambda s: "attempt 2]" in s and s.rstrip().count("[s] start the trial") >= 2, "the second start")
        keys("PageDown")
        wait_for(lambda s: "RECORDING e1-S-1 -> bags/e1-S-1_a2.bag" in s, "the second recording")
        walks0 = walker.walked()  # this walk ends after its recording started
        wait_walks(walker, "sim_participant: walked", walks0 + 1)
        d = folder_of(root)
        m = json.load(open(os.path.join(d, "manifest.json")))
        assert [a["status"] for a in m["attempts"]] == ["aborted", "recording"] and m["side"] == "right"
        subprocess.run(tmux + ["kill-server"])  # the terminal closes: SIGHUP
        m = wait_manifest(d, lambda m: m["attempts"][1]["status"] != "recording", None, "the attempt marked", 60)
        assert m["attempts"][1]["status"] == "interrupted", open(str(tmp_path / "session.err")).read()[-3000:]
        assert m["attempts"][0]["reason"] == "checked the presenter's stop" and "stopped" in m["attempts"][0]
        assert walker.output().count("sim_participant: stopped") == stops0 + 1
        p = subprocess.run(["rostopic", "echo", "-n", "1", "/safety/state/armed"], env=walker.env,
                           stdout=subprocess.PIPE, text=True, timeout=60)
        assert p.stdout.split()[0] == "False", p.stdout  # disarmed by the dying tool
        stamp, v0, took, after, _ = stop_in_bag(os.path.join(d, "bags", "e1-S-1_a1.bag"))
        print("presenter stop at %.2f m/s: at rest %.3f s later (e-stop's time %.3f s)" % (v0, took, estop_time(v0)))
        assert took <= estop_time(v0) + STOP_SLACK and after < 0.02
    finally:
        subprocess.run(tmux + ["kill-server"], stderr=subprocess.DEVNULL)


@pytest.mark.parametrize("how, code", [("SIGTERM", 130), ("SIGHUP", 130), ("SIGINT", 130), ("bug", 1)])
def test_signals_and_a_failing_tool_disarm_first(tmp_path, monkeypatch, how, code):
    """main()'s wiring: whatever ends the tool mid-session, the session's abandon (the disarm first) runs."""
    from fuzzy_walker import session
    calls = []

    class FakeSession:
        def __init__(self, manifest, keys):
            self.keys = None

        def run(self):
            calls.append("run")
            if how == "bug":
                raise ZeroDivisionError("a bug")
            os.kill(os.getpid(), getattr(signal, how))
            time.sleep(5)
            calls.append("not interrupted")

        def abandon(self, status, reason):
            calls.append(("abandon", status))
    monkeypatch.setattr(session, "Session", FakeSession)
    monkeypatch.setattr(session.graph, "wait_master", lambda timeout=0: True)
    monkeypatch.setattr(session, "graph_side", lambda: "right")
    monkeypatch.setattr(session, "launch_record", lambda folder: {"version": "test"})
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        rc = session.main(["--participant", "P01", "--out-root", str(tmp_path), "--script", str(tmp_path / "none")])
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
    assert rc == code
    assert calls == ["run", ("abandon", "failed" if how == "bug" else "interrupted")]


def test_resume_refuses_another_order(tmp_path, capsys):
    """The order is fixed when a session is created: --resume with another one is refused before anything runs."""
    from fuzzy_walker import session
    from fuzzy_walker.manifest import Manifest
    Manifest.create(str(tmp_path), "P03", "right", ["S"], 1, {"min_free_mb": 1}, "pc-cc")
    with pytest.raises(SystemExit) as e:
        session.main(["--resume", str(tmp_path), "--order", "cc-pc", "--script", "k"])
    assert e.value.code == 2 and "fixed when it was created" in capsys.readouterr().err
    assert Manifest.load(str(tmp_path)).data["attempts"] == []
