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
MIN_FREE_MB = 1100  # the session's least floor (rosbag's own is 1 GiB)


def script(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def protocol_script(tasks=3, cc_rating="4", pc_rating="5"):
    # the first trial is redone once (through the tool's own keys), with a reason
    redo = ["s", "wait_idle", "e", "stumbled at the start", "r", "the participant stumbled"]
    return redo + ONE_TRIAL * tasks + [cc_rating, "y"] + ONE_TRIAL * tasks + [pc_rating]


# ------------------------------------------------------------------ without ROS

def test_the_plan_is_experiment_1_then_2_each_task_by_repetition():
    from fuzzy_walker import manifest
    p = manifest.plan(["S", "SL"], 2)
    assert [i["id"] for i in p] == ["e1-S-1", "e1-S-2", "e1-SL-1", "e1-SL-2", "e2-S-1", "e2-S-2", "e2-SL-1", "e2-SL-2"]
    assert {i["controller"] for i in p if i["experiment"] == 1} == {"CC"}
    assert {i["controller"] for i in p if i["experiment"] == 2} == {"PC"}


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


def start_session(walker, root, script_path, *args, preflight=PREFLIGHT):
    argv = ["rosrun", "fuzzy_walker", "session", "--participant", "P07", "--side", "right", "--out-root", str(root),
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
    p = start_session(walker, root, script(tmp_path / "part1.txt", ONE_TRIAL * 2 + ["s", "wait_idle"]),
                      "--tasks", "S,SL,SR", "--reps", "1")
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
    rest = ONE_TRIAL + ["4", "y"] + ONE_TRIAL * 3 + ["5"]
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
    r0, r1 = open(os.path.join(d0, "report.md")).read(), open(os.path.join(d, "report.md")).read()
    trials_table = lambda rows: [r for r in rows if not r.startswith("e")]  # noqa: E731 (attempts differ)
    assert trials_table(headings_and_rows(r1)) == trials_table(headings_and_rows(r0))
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
    rc, out = finish(start_session(walker, root, script(tmp_path / "keys.txt", ["s", "q"]), "--tasks", "S", "--reps",
                                   "1", preflight="--ft-rate 5000 --duration 0.5 --camera external"))
    assert rc == 0, out[-3000:]  # the experimenter quit
    assert "the trial cannot start while preflight fails" in out and "FAIL  F/T rate" in out
    assert "RECORDING" not in out
    d = folder_of(root)
    assert json.load(open(os.path.join(d, "manifest.json")))["attempts"] == []
    assert os.listdir(os.path.join(d, "bags")) == []


def test_a_refused_calibration_stops_before_experiment_2_with_the_reason(walker, tmp_path):
    root = tmp_path / "sessions"
    rc, out = finish(start_session(walker, root, script(tmp_path / "keys.txt", ONE_TRIAL + ["3"]),
                                   "--tasks", "S", "--reps", "1"))
    assert rc == 3, out[-4000:]
    assert "the calibration is refused, so there is no Experiment 2" in out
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
                                                                                     ONE_TRIAL * 3),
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
