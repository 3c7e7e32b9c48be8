"""A short end-to-end simulated trial (one virtual user, the three tasks, both experiments, the paper's and the
improved fuzzy controller) through the real graph: simulated Axia80 over RDT/UDP, simulated Ranger on the
in-process CAN wire, noisy late camera."""
import json
import math
import os
import shutil
import signal
import subprocess

import pytest
import yaml

TOPICS = ["/intent/abduction", "/ft/handle", "/base/odom", "/cmd/safe", "/controller/state", "/safety/state",
          "/sim/user", "/sim/base_pose"]
# two F/T samples per 50 Hz command, fewer while the supervisor steps on its timer between trials and when the
# loaded machine drops a wrench; more than two would mean samples the virtual user never put on the handle
HANDLE_PER_COMMAND = (1.3, 2.3)
TRAVELLED = 15.0  # [m] of the 21 m the three courses are long (5 + 8 + 8): cut corners and early stops allowed
# [deg] how near the thresholds come back to user 5's Table I: Middle from plenty of straight walking, the turn
# postures from a few seconds of turning each
MIDDLE_TOLERANCE, TURN_TOLERANCE = 1.5, 4.0
GRIP_ERROR_P95 = 0.05  # [N m] grip against wrist torque: the simulated sensor's count resolution, no more
LEVER_ARM = 1.0  # [N m] below the push's lever arm (0.3 m x a 7 N push) that the sensor's own torque carries
LEANING, HANDS_OFF = 15.0, 5.0  # [N] the vertical load while walking, and what is left of it between trials


def test_every_run_gets_its_own_folder(tmp_path):
    from fuzzy_walker.runfolder import new_run_folder
    dirs = {new_run_folder(str(tmp_path)) for _ in range(5)}  # same second, five folders
    assert len(dirs) == 5 and all(os.path.isdir(d) for d in dirs)


def test_each_seed_runs_with_the_same_arguments_but_its_seed():
    from fuzzy_walker import trial
    argv = ["--users", "5", "--seeds", "1,2", "--out-root=/x", "--seed", "9", "--variants", "PC-improved", "--rviz"]
    assert trial.seed_argv(argv, 2, "/r") == ["--users", "5", "--variants", "PC-improved", "--rviz",
                                              "--seed", "2", "--out-root", "/r"]


def run_trial(root, *args):
    if shutil.which("rosrun") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")
    p = subprocess.Popen(["rosrun", "fuzzy_walker", "trial", "--out-root", str(root)] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=600)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGINT)  # the runner stops the graph it started
        out, _ = p.communicate(timeout=60)
        pytest.fail("the trial did not finish in 10 minutes:\n" + out[-3000:])
    (d,) = [os.path.join(root, x) for x in os.listdir(root)]
    return p.returncode, out, d


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    return run_trial(tmp_path_factory.mktemp("trials"), "--users", "5")


def drift_tracker(states, start, drift_dps, time_constant):
    """Where the adaptation's first-order law (core::MiddleAdaptation) would end if it saw only the virtual
    user's true drift, drift_dps * (t - start) [deg], and learnt in exactly the periods the controller did:
    the yardstick for one session, whose learning time varies from run to run with the walking."""
    offset, prev = 0.0, None
    for m in states:
        if not m.adaptation:
            continue
        t = m.header.stamp.to_sec()
        if prev is not None and m.adapting:
            offset += (1.0 - math.exp(-(t - prev) / time_constant)) * (drift_dps * (t - start) - offset)
        prev = t
    return offset


MIN_LEARNING = 0.05  # share of control periods learnt in: below it the session gives the adaptation nothing to judge
NO_DRIFT_SPREAD = 0.2  # [deg] the same session without a drift ends below this: a drift must end above it
OVERSHOOT = 0.5  # [deg] beyond the drift accumulated: the learning follows the noisy measured abduction
TRACKING = (0.25, 0.25)  # [deg] + share of the tracker's offset: the law seen through noisy skeletons


def test_adaptation_follows_a_drifting_posture(tmp_path):
    """The virtual user's posture drifts 1 deg/min upwards after calibration (the option, off by default); the
    online adaptation moves the abduction terms up after it, within the drift the session accumulated.

    The offset it reaches depends on how long, and when, the session walked straight, which varies from run to
    run with the walking (user 5's straight walking under PC can swing enough to stop the learning for long
    stretches). So it is held against drift_tracker on the same session, not only against fixed bounds."""
    import rosbag
    from fuzzy_walker.cfg import FuzzyControllerConfig
    drift = 1.0  # [deg/min]
    rc, out, d = run_trial(tmp_path, "--users", "5", "--variants", "PC-all", "--posture-drift", "%g" % drift)
    assert rc == 0, out[-4000:]
    s = json.load(open(os.path.join(d, "summary.json")))
    assert s["posture_drift"] == drift
    a = s["adaptation"]["5-PC-all"]
    with rosbag.Bag(os.path.join(d, "bags", "exp2_user5_PC-all.bag")) as bag:
        start, span = bag.get_start_time(), bag.get_end_time() - bag.get_start_time()
        states = [m for _, m, _ in bag.read_messages(topics=["/controller/state"])]
    expected = drift_tracker(states, start, drift / 60.0, FuzzyControllerConfig.defaults["adapt_time_constant"])
    figures = ("posture drift %g deg/min over a %.0f s session: the adaptation ended at %+.2f deg (largest %.2f; "
               "a tracker of the true drift, learning when it did, %+.2f), learning %.0f %% of the time" % (
                   drift, span, a["final_offset"], a["max_offset"], expected, 100 * a["learning"]))
    print(figures)
    # Each assertion names the figures, so that a failure in a loaded CI run says which part of the session went
    # wrong (too little learning time, or learning that did not follow the drift).
    assert a["learning"] > MIN_LEARNING, figures
    assert NO_DRIFT_SPREAD < a["final_offset"] <= drift * span / 60.0 + OVERSHOOT, figures
    assert abs(a["final_offset"] - expected) <= TRACKING[0] + TRACKING[1] * expected, figures
    assert "**Adaptation.**" in open(os.path.join(d, "report.md")).read()


def test_trial_runs_both_experiments_and_prints_the_tables(run):
    rc, out, d = run
    assert rc == 0, out[-4000:]
    for needle in ("Table I.", "Table II.", "Table III.", "Terms.", "Targets", "come from a simulation",
                   "exp2 user 5 SR rep 1 CC-grip", "exp2 user 5 SR rep 1 PC-paper", "exp2 user 5 SR rep 1 PC-improved"):
        assert needle in out
    report = open(os.path.join(d, "report.md")).read()
    assert "Table III." in report
    for task in ("S", "SL", "SR"):
        for what in ("heading", "torque", "path"):
            assert os.path.getsize(os.path.join(d, "%s_%s.png" % (what, task))) > 5000


def test_trial_thresholds_follow_the_virtual_users_table_one(run):
    rc, out, d = run
    prof = yaml.safe_load(open(os.path.join(d, "thresholds", "user5_PC-paper.yaml")))
    assert prof["torque_source"] == "sensor"
    assert prof["angle_low_center"] < prof["angle_middle_center"] < prof["angle_high_center"]
    assert prof["torque_negative_center"] < prof["torque_neutral_center"] < prof["torque_positive_center"]
    # the paper's user 5 (Table I: 39.06 L, 27.17 S, 20.34 R) comes back out of the simulated recording
    assert prof["angle_middle_center"] == pytest.approx(27.17, abs=MIDDLE_TOLERANCE)
    assert prof["angle_high_center"] == pytest.approx(39.06, abs=TURN_TOLERANCE)
    assert prof["angle_low_center"] == pytest.approx(20.34, abs=TURN_TOLERANCE)
    # the improved calibration: the same centres, the grip torque's terms around the relaxed hand
    imp = yaml.safe_load(open(os.path.join(d, "thresholds", "user5_PC-improved.yaml")))
    assert imp["torque_source"] == "grip" and imp["torque_neutral_center"] == 0.0
    assert imp["torque_negative_center"] < 0.0 < imp["torque_positive_center"]
    assert imp["angle_middle_center"] == prof["angle_middle_center"]


def test_trial_bags_hold_the_real_interfaces(run):
    import rosbag
    rc, out, d = run
    for name, law in (("exp1_user5", "admittance"), ("exp2_user5_CC-grip", "admittance"),
                      ("exp2_user5_PC-paper", "fuzzy"), ("exp2_user5_PC-improved", "fuzzy")):
        with rosbag.Bag(os.path.join(d, "bags", "%s.bag" % name)) as bag:
            info = bag.get_type_and_topic_info().topics
            for t in TOPICS:
                assert info[t].message_count > 0, (name, t)
            # the F/T stream reached the controllers through the RDT driver, one record per wrench of the
            # virtual user (100 Hz of simulated time)
            ratio = info["/ft/handle"].message_count / info["/cmd/safe"].message_count
            assert HANDLE_PER_COMMAND[0] < ratio < HANDLE_PER_COMMAND[1], ratio
            states = [m for _, m, _ in bag.read_messages(["/controller/state"])]
            assert law in {m.controller for m in states}
            if name == "exp2_user5_CC-grip":  # the admittance law on the grip torque
                sources = [m.torque_source for m in states if m.controller == "admittance"]
                assert sources.count("grip") > 0.95 * len(sources), set(sources)
            cmds = [m.twist for _, m, _ in bag.read_messages(["/cmd/safe"])]
            assert all(math.isfinite(c.linear.x) and math.isfinite(c.angular.z) for c in cmds)
            assert max(c.linear.x for c in cmds) > 0.1
            poses = [m for _, m, _ in bag.read_messages(["/sim/base_pose"])]
            travelled = sum(math.hypot(b.x - a.x, b.y - a.y) for a, b in zip(poses, poses[1:]))
            assert travelled > TRAVELLED  # three courses, driven over CAN


def test_trial_fuzzy_controller_lowers_wrist_torque_for_user_five(run):
    rc, out, d = run
    s = json.load(open(os.path.join(d, "summary.json")))
    t3 = s["table3"]["5"]
    for v in ("PC-paper", "PC-improved"):
        for direction in ("S", "R"):
            assert t3["%s-%s" % (direction, v)]["abs"] < t3["%s-CC" % direction]["abs"], (v, t3)
    assert s["not_completed"] == []
    assert s["lowers_S_and_R_for_every_user"] == {"CC-grip": True, "PC-paper": True, "PC-improved": True}
    # CC-grip: the same admittance law on the grip torque, so the push's lever arm no longer needs countering
    assert t3["S-CC-grip"]["abs"] < 0.5 * t3["S-CC"]["abs"], t3
    assert {r["target"] for r in s["targets"]["PC-improved"]} >= {"every trial completes", "S yaw-rate sd below CC's"}


def grip_against_wrist(handle, truth, chunk=5.0, max_lag=1.0, k=25):
    """handle: [(stamp, grip, sensor yaw torque)] of ft/handle, truth: [(stamp, wrist, torque on the handle)] of
    sim/user. The records' stamps come from the F/T driver's sample clock, whose learned delay can sit a few
    hundred ms off the wrench's own time after a loaded start-up; so, per `chunk` s of the session, the lag that
    best aligns the sensor's torque with the torque on the handle (the wrist's tremor makes the match sharp),
    and at that lag the |error| of k-sample (0.5 s) means of the grip torque against the wrist torque."""
    import numpy as np
    h, tr = np.array(sorted(handle)), np.array(truth)
    lags = np.arange(-max_lag, max_lag + 1e-9, 0.005)
    errs, chosen = [], []
    t0 = tr[0, 0]
    while t0 < tr[-1, 0]:
        c = tr[(tr[:, 0] >= t0) & (tr[:, 0] < t0 + chunk)]
        t0 += chunk
        if len(c) < 2 * k:
            continue
        cost = [np.mean(np.abs(np.interp(c[:, 0] + lag, h[:, 0], h[:, 2]) - c[:, 2])) for lag in lags]
        lag = lags[int(np.argmin(cost))]
        chosen.append(lag)
        g = np.interp(c[:, 0] + lag, h[:, 0], h[:, 1])
        errs.append(np.abs(np.convolve(g, np.ones(k) / k, "valid") - np.convolve(c[:, 1], np.ones(k) / k, "valid")))
    return np.concatenate(errs), np.array(chosen)


def test_grip_torque_from_the_simulated_sensor_is_the_users_wrist_torque(run):
    """HandleStage's grip torque, computed from the simulated Axia80's wrench and the walker's grip point, equals the
    virtual user's ground-truth wrist torque (the sensor adds only its count resolution), while the sensor's own
    torque carries the push's lever arm."""
    import numpy as np
    import rosbag
    rc, out, d = run
    with rosbag.Bag(os.path.join(d, "bags", "exp2_user5_PC-improved.bag")) as bag:
        handle = [(m.header.stamp.to_sec(), m.grip_torque, m.yaw_torque) for _, m, _ in bag.read_messages(["/ft/handle"])]
        truth = [(m.header.stamp.to_sec(), m.wrist_torque, m.handle_torque) for _, m, _ in bag.read_messages(["/sim/user"])]
    err, lags = grip_against_wrist(handle, truth)
    print("grip vs wrist: |error| of 0.5 s means %s (50/95/99 %%), stamp lags %.3f-%.3f s" % (
        np.round(np.percentile(err, [50, 95, 99]), 4), lags.min(), lags.max()))
    assert len(lags) >= 10
    assert np.percentile(err, 95) < GRIP_ERROR_P95, np.percentile(err, [50, 95, 99])
    # the sensor's own torque, against the wrist, is off by the push's lever arm
    sensor_err, _ = grip_against_wrist([(t, yaw, yaw) for t, _, yaw in handle], truth)
    assert np.median(sensor_err) > LEVER_ARM


def test_no_false_stop_while_the_user_walks(run):
    """The virtual user's push and lean oscillate with gait; only a release or a fault may stop the walker
    between the push's build-up and the finish line (metrics.false_stops)."""
    rc, out, d = run
    s = json.load(open(os.path.join(d, "summary.json")))
    assert s["false_stop_count"] == 0, s["false_stops"]
    # and the virtual user did lean on the handle: the bags carry the vertical load the contact test reads
    import rosbag
    with rosbag.Bag(os.path.join(d, "bags", "exp1_user5.bag")) as bag:
        loads = [m.vertical_load for _, m, _ in bag.read_messages(["/ft/handle"])]
    assert max(loads) > LEANING and min(loads) < HANDS_OFF


def test_a_signal_stops_the_run_and_its_graph(tmp_path):
    """SIGTERM, or SIGINT even when the run was started from a script with SIGINT ignored, stops the run: the
    graph, the ROS master and the recorder it started are gone, and the exit status says it did not finish."""
    if shutil.which("rosrun") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")
    import time
    for sig in (signal.SIGTERM, signal.SIGINT):
        p = subprocess.Popen(["rosrun", "fuzzy_walker", "trial", "--users", "5", "--out-root", str(tmp_path / sig.name)],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
        lines = []
        deadline = time.monotonic() + 120
        for line in p.stdout:  # until the first trial is done: the graph, the master and a recorder run
            lines.append(line)
            if "exp1 user 5" in line or time.monotonic() > deadline:
                break
        assert any("exp1 user 5" in line for line in lines), "".join(lines)[-3000:]
        os.kill(p.pid, sig)
        try:
            out, _ = p.communicate(timeout=90)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            pytest.fail("%s did not stop the run in 90 s" % sig.name)
        assert p.returncode != 0
        assert "interrupted" in out and "graph stopped" in out, out[-3000:]
        time.sleep(2.0)
        left = subprocess.run(["pgrep", "-s", str(p.pid)], capture_output=True, text=True).stdout.split()
        assert not left, "%s left processes of the run: %s" % (sig.name, left)
