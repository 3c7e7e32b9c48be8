"""The Experiment-1 analysis: statistics against scipy, the pipeline on a synthetic session with known answers,
and the `calibrate` tool on rosbags (refusals, read-only input)."""
import hashlib
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy import stats

from fuzzy_walker import analysis

RNG = np.random.default_rng(11)


# ------------------------------------------------------------------ statistics vs scipy / numpy

@pytest.mark.parametrize("n,window", [(200, 60), (60, 60), (500, 1), (1000, 7)])
def test_moving_average_matches_convolution(n, window):
    x = RNG.normal(size=n)
    ref = np.convolve(x, np.ones(window) / window, mode="valid")
    np.testing.assert_allclose(analysis.moving_average(x, window), ref, rtol=1e-10, atol=1e-12)


def test_moving_average_short_input_is_empty():
    assert len(analysis.moving_average(np.ones(10), 60)) == 0


def test_centred_average_skips_gaps_and_refuses_mostly_empty_windows():
    x = RNG.normal(size=400)
    x[100:140] = np.nan
    out = analysis.centred(x, 60)
    lo = 29
    for i in range(len(x)):
        w = x[i - lo:i - lo + 60] if i - lo >= 0 and i - lo + 60 <= len(x) else None
        if w is None:
            assert np.isnan(out[i])
            continue
        good = w[np.isfinite(w)]
        if len(good) >= 30:
            assert out[i] == pytest.approx(good.mean(), abs=1e-10)
        else:
            assert np.isnan(out[i])


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.9, -0.7])
def test_pearson_matches_scipy(rho):
    x = RNG.normal(size=500)
    y = rho * x + math.sqrt(1 - rho * rho) * RNG.normal(size=500)
    assert analysis.pearson(x, y) == pytest.approx(stats.pearsonr(x, y)[0], abs=1e-12)


def test_pearson_rejects_bad_input():
    with pytest.raises(ValueError):
        analysis.pearson([1, 2], [1, 2])
    assert math.isnan(analysis.pearson([1, 1, 1], [1, 2, 3]))


@pytest.mark.parametrize("shift,n", [(0.0, 50), (0.3, 20), (-1.0, 300), (2.0, 3)])
def test_paired_t_matches_scipy(shift, n):
    a = RNG.normal(size=n)
    b = a + shift + RNG.normal(scale=0.8, size=n)
    t, p, df = analysis.paired_t(a, b)
    ref = stats.ttest_rel(a, b)
    assert t == pytest.approx(ref.statistic, rel=1e-10)
    assert p == pytest.approx(ref.pvalue, rel=1e-8)
    assert df == n - 1


def test_mean_sd_is_sample_sd():
    x = RNG.normal(size=99)
    m, s = analysis.mean_sd(x)
    assert m == pytest.approx(np.mean(x)) and s == pytest.approx(np.std(x, ddof=1))


def test_hold_resample_holds_and_marks_gaps():
    grid = np.arange(0.0, 2.0, 0.02)
    t = np.array([0.0, 0.5, 0.51, 1.5])
    v = np.array([1.0, 2.0, 3.0, 4.0])
    out = analysis.hold_resample(t, v, grid, 0.25)
    assert out[0] == 1.0 and out[10] == 1.0  # 0.2 s after the first sample
    assert np.isnan(out[20])  # 0.4 s old
    assert out[30] == 3.0  # 0.6: newest is 0.51
    assert np.isnan(out[60])  # 1.2: 0.69 s old
    assert out[80] == 4.0


# ------------------------------------------------------------------ the pipeline on a synthetic session

TRUE = {"angle": {"L": 31.0, "S": 22.0, "R": 16.0}, "torque": {"L": 2.0, "S": 0.2, "R": -1.8}}


def synthetic_session(kinds=("SL", "SR", "S", "SL", "SR"), gaps=True, seed=2, angles=None):
    """Times and values of a session: each trial 2 s acceleration, 8 s straight, (6 s turn, 8 s straight),
    1 s deceleration, then 5 s standing. Angle at 30 Hz with 0.5 deg noise, torque at 200 Hz, odom 50 Hz."""
    rng = np.random.default_rng(seed)
    angles = angles or TRUE["angle"]
    odom_t, speed, rate, ang_t, ang, tq_t, tq = [], [], [], [], [], [], []
    t = 0.0
    for kind in kinds:
        legs = [("acc", 2.0), ("S", 8.0)] + ([(kind[1], 6.0), ("S", 8.0)] if kind != "S" else []) + [("dec", 1.0), ("rest", 5.0)]
        for what, dur in legs:
            end = t + dur
            direction = what if what in "LRS" and len(what) == 1 else "S"
            w = {"L": 0.3, "R": -0.3}.get(what, 0.0)
            v = {"acc": 0.2, "dec": 0.2, "rest": 0.0}.get(what, 0.4)
            for tt in np.arange(t, end, 0.02):
                odom_t.append(tt)
                speed.append(v)
                rate.append(w)
            for tt in np.arange(t, end, 1 / 30.0):
                if gaps and rng.random() < 0.02:  # the person lost for 0.4 s now and then
                    continue
                ang_t.append(tt)
                ang.append(angles[direction] + 0.5 * rng.normal())
            for tt in np.arange(t, end, 0.005):
                tq_t.append(tt)
                tq.append(TRUE["torque"][direction] + 0.3 * rng.normal())
            t = end
    a_t, a_v = np.array(ang_t), np.array(ang)
    if gaps:  # two long gaps inside trials
        keep = ~(((a_t > 12.0) & (a_t < 12.6)) | ((a_t > 70.0) & (a_t < 70.5)))
        a_t, a_v = a_t[keep], a_v[keep]
    return {"angle": (a_t, a_v), "torque": (np.array(tq_t), np.array(tq)), "speed": (np.array(odom_t), np.array(speed)),
            "yaw_rate": (np.array(odom_t), np.array(rate))}


def test_analysis_recovers_the_session():
    r = analysis.analyse(synthetic_session())
    kinds = [t["type"] for t in r["trials"]]
    assert kinds == ["SL", "SR", "S", "SL", "SR"]  # gaps do not split trials
    for d in "LSR":
        assert r["table1"][d]["angle"][0] == pytest.approx(TRUE["angle"][d], abs=1.0)
        assert r["table1"][d]["torque"][0] == pytest.approx(TRUE["torque"][d], abs=0.25)
    assert r["table1"]["t_LS"]["t"] > 10 and r["table1"]["t_LS"]["p"] < 0.05
    assert r["table1"]["t_SR"]["t"] > 10 and r["table1"]["t_SR"]["p"] < 0.05
    assert r["table2"]["SL"]["mean"] > 0.8 and r["table2"]["SR"]["mean"] > 0.8
    assert r["table2"]["SL"]["trials"] == 2
    prof = analysis.profile_from(r)
    assert prof["angle_low_center"] < prof["angle_middle_center"] < prof["angle_high_center"]
    assert prof["angle_high_center"] == pytest.approx(TRUE["angle"]["L"], abs=1.0)
    gap = prof["angle_middle_center"] - prof["angle_low_center"]
    assert prof["angle_low_width"] == pytest.approx(gap / 3.0)
    assert prof["torque_negative_center"] < prof["torque_neutral_center"] < prof["torque_positive_center"]


def test_left_arm_profile_puts_the_left_turn_angle_low():
    # a left arm abducts when turning right (towards the impaired side)
    left_arm = {"L": 16.0, "S": 22.0, "R": 31.0}
    s = synthetic_session(angles=left_arm)
    prof = analysis.profile_from(analysis.analyse(s, side="left"))
    assert prof["side"] == "left"
    assert prof["angle_low_center"] == pytest.approx(left_arm["L"], abs=1.0)
    assert prof["angle_high_center"] == pytest.approx(left_arm["R"], abs=1.0)
    assert prof["torque_negative_center"] < 0 < prof["torque_positive_center"]  # torque is not mirrored
    with pytest.raises(analysis.AnalysisError, match="do not separate"):
        analysis.profile_from(analysis.analyse(s, side="right"))
    with pytest.raises(analysis.AnalysisError, match="side"):
        analysis.analyse(s, side="both")


def test_analysis_refuses_sessions_it_cannot_calibrate():
    with pytest.raises(analysis.AnalysisError, match="no speed samples"):
        s = synthetic_session()
        s["speed"] = (np.empty(0), np.empty(0))
        analysis.analyse(s)
    r = analysis.analyse(synthetic_session(kinds=("SL", "S")))
    with pytest.raises(analysis.AnalysisError, match="no samples"):
        analysis.profile_from(r)  # no right turn in the session
    s = synthetic_session()
    s["speed"] = (s["speed"][0], np.zeros_like(s["speed"][1]))
    with pytest.raises(analysis.AnalysisError, match="no trial"):
        analysis.analyse(s)
    # means that ascend but lie closer together than the controller's smallest term width can separate
    r = analysis.analyse(synthetic_session())
    for k, v in (("L", 20.02), ("S", 20.0), ("R", 19.99)):
        r["table1"][k]["angle"] = (v, 1.0)
    with pytest.raises(analysis.AnalysisError, match="too close together"):
        analysis.profile_from(r)


# ------------------------------------------------------------------ rosbags and the calibrate tool

def write_bag(path, session, topics=("abduction", "handle", "odom"), side="right"):
    import rosbag
    import rospy
    from nav_msgs.msg import Odometry
    from fuzzy_walker.msg import Abduction, HandleInput

    with rosbag.Bag(path, "w") as bag:
        if "abduction" in topics:
            for t, v in zip(*session["angle"]):
                m = Abduction()
                m.header.stamp = rospy.Time.from_sec(1000.0 + t)
                m.side, m.valid, m.angle_raw_deg, m.angle_deg = side, True, v, v
                bag.write("/intent/abduction", m, m.header.stamp)
            m = Abduction()  # an invalid skeleton is ignored
            m.header.stamp = rospy.Time.from_sec(1000.5)
            m.valid, m.angle_raw_deg = False, 0.0
            bag.write("/intent/abduction", m, m.header.stamp)
        if "handle" in topics:
            for t, v in zip(*session["torque"]):
                m = HandleInput()
                m.header.stamp = rospy.Time.from_sec(1000.0 + t)
                m.push_force, m.yaw_torque = 12.0, v
                bag.write("/ft/handle", m, m.header.stamp)
        if "odom" in topics:
            for t, v, w in zip(session["speed"][0], session["speed"][1], session["yaw_rate"][1]):
                m = Odometry()
                m.header.stamp = rospy.Time.from_sec(1000.0 + t)
                m.twist.twist.linear.x, m.twist.twist.angular.z = v, w
                bag.write("/base/odom", m, m.header.stamp)


def calibrate(*args):
    return subprocess.run([sys.executable, "-m", "fuzzy_walker.calibrate"] + list(args),
                          capture_output=True, text=True, timeout=120)


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def test_calibrate_writes_a_profile_and_leaves_the_bag_alone(tmp_path):
    pytest.importorskip("rosbag")
    bag = str(tmp_path / "session.bag")
    write_bag(bag, synthetic_session())
    before, mtime = sha(bag), os.path.getmtime(bag)
    out = str(tmp_path / "user6.yaml")
    r = calibrate(bag, "--side", "right", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "Table I" in r.stdout and "Table II" in r.stdout
    assert sha(bag) == before and os.path.getmtime(bag) == mtime
    import yaml
    prof = yaml.safe_load(open(out))
    assert prof["side"] == "right"
    assert prof["angle_high_center"] == pytest.approx(TRUE["angle"]["L"], abs=1.0)
    assert prof["angle_low_center"] == pytest.approx(TRUE["angle"]["R"], abs=1.0)
    assert prof["torque_neutral_center"] == pytest.approx(TRUE["torque"]["S"], abs=0.25)
    # the same numbers as the library gives on the same data
    lib = analysis.profile_from(analysis.analyse(analysis.read_bag(bag)[0]))
    for k, v in lib.items():
        assert prof[k] == (pytest.approx(v, abs=1e-4) if isinstance(v, float) else v)
    # it does not overwrite without --force
    r = calibrate(bag, "--side", "right", "--out", out)
    assert r.returncode == 2 and "exists" in r.stderr
    assert calibrate(bag, "--side", "right", "--out", out, "--force").returncode == 0
    assert sha(bag) == before


def test_calibrate_refuses_a_bag_without_the_topics(tmp_path):
    pytest.importorskip("rosbag")
    bag = str(tmp_path / "no_camera.bag")
    write_bag(bag, synthetic_session(), topics=("handle", "odom"))
    before = sha(bag)
    out = tmp_path / "u.yaml"
    r = calibrate(bag, "--side", "right", "--out", str(out))
    assert r.returncode == 3
    assert "/intent/abduction" in r.stderr
    assert not out.exists() and sha(bag) == before


def test_calibrate_refuses_bad_usage(tmp_path):
    r = calibrate(str(tmp_path / "missing.bag"), "--side", "right", "--out", str(tmp_path / "u.yaml"))
    assert r.returncode == 2 and "no such bag" in r.stderr
    r = calibrate("x.bag", "--side", "up", "--out", "u.yaml")
    assert r.returncode == 2
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag at all")
    r = calibrate(str(junk), "--side", "right", "--out", str(tmp_path / "u.yaml"))
    assert r.returncode == 3 and "cannot read" in r.stderr


@pytest.mark.parametrize("bad", [{"trim": -1.0}, {"turn_rate": float("nan")}, {"max_gap": 0.0},
                                 {"rate_window": 2.5}, {"moving_speed": float("inf")}, {"window": 60}])
def test_absurd_analysis_parameters_are_refused(bad):
    with pytest.raises(analysis.AnalysisError, match="parameter"):
        analysis.analyse(synthetic_session(), params=bad)


def test_calibrate_refuses_absurd_parameters(tmp_path):
    (tmp_path / "x.bag").write_bytes(b"")  # checked before the bag is opened
    r = calibrate(str(tmp_path / "x.bag"), "--side", "right", "--out", str(tmp_path / "u.yaml"), "--turn-rate", "-0.1")
    assert r.returncode == 2 and "turn_rate" in r.stderr


def test_non_finite_odometry_in_a_bag_is_skipped(tmp_path):
    pytest.importorskip("rosbag")
    import rosbag
    import rospy
    from nav_msgs.msg import Odometry
    bag = str(tmp_path / "nan.bag")
    write_bag(bag, synthetic_session())
    with rosbag.Bag(bag, "a") as b:
        for k in range(50):
            m = Odometry()
            m.header.stamp = rospy.Time.from_sec(1000.0 + 15.0 + 0.013 * k)
            m.twist.twist.linear.x = float("nan")
            b.write("/base/odom", m, m.header.stamp)
    series, _ = analysis.read_bag(bag)
    assert np.all(np.isfinite(series["speed"][1])) and np.all(np.isfinite(series["yaw_rate"][1]))
    r = analysis.analyse(series)
    assert [t["type"] for t in r["trials"]] == ["SL", "SR", "S", "SL", "SR"]


def test_calibrate_session_without_right_turns_says_so(tmp_path):
    pytest.importorskip("rosbag")
    bag = str(tmp_path / "left_only.bag")
    write_bag(bag, synthetic_session(kinds=("SL", "SL")))
    r = calibrate(bag, "--side", "right", "--out", str(tmp_path / "u.yaml"))
    assert r.returncode == 3 and "no samples" in r.stderr
