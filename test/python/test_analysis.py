"""The Experiment-1 analysis: the statistics' contracts, the pipeline on a synthetic session with known answers,
and the `calibrate` tool on rosbags (refusals, read-only input)."""
import hashlib
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml
from scipy import stats

from fuzzy_walker import analysis, calibration

RNG = np.random.default_rng(11)


# ------------------------------------------------------------------ statistics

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


def test_pearson_is_the_correlation_of_the_two_series():
    x = np.arange(10.0)
    assert analysis.pearson(x, 3.0 * x - 2.0) == pytest.approx(1.0)
    assert analysis.pearson(x, -0.5 * x) == pytest.approx(-1.0)
    # dx = (-1, 0, 1), dy = (-4/3, -1/3, 5/3): r = 3 / sqrt(2 * 42/9)
    assert analysis.pearson([1, 2, 3], [1, 2, 4]) == pytest.approx(3.0 / math.sqrt(2.0 * 42.0 / 9.0))


def test_pearson_rejects_bad_input():
    with pytest.raises(ValueError):
        analysis.pearson([1, 2], [1, 2])
    assert math.isnan(analysis.pearson([1, 1, 1], [1, 2, 3]))


def test_paired_t_tests_the_differences_a_minus_b():
    # d = a - b = (-1, 0, -1, 1, -1): mean -0.4, sd sqrt(0.8), so t = -0.4 / (sqrt(0.8) / sqrt(5)) = -1, df 4,
    # and the two-sided p is twice the t distribution's tail beyond 1 with 4 degrees of freedom
    t, p, df = analysis.paired_t([1, 2, 3, 4, 5], [2, 2, 4, 3, 6])
    assert t == pytest.approx(-1.0) and df == 4
    assert p == pytest.approx(2.0 * stats.t.sf(1.0, 4))
    t_swapped, p_swapped, _ = analysis.paired_t([2, 2, 4, 3, 6], [1, 2, 3, 4, 5])
    assert t_swapped == pytest.approx(1.0) and p_swapped == pytest.approx(p)
    with pytest.raises(ValueError):
        analysis.paired_t([1.0], [2.0])
    # differences without spread: certain when not zero, undefined when zero
    assert analysis.paired_t([2, 3, 4], [1, 2, 3]) == (float("inf"), 0.0, 2)
    t0, p0, _ = analysis.paired_t([1, 2, 3], [1, 2, 3])
    assert math.isnan(t0) and math.isnan(p0)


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
PUSH, LEVER = 12.0, 0.3  # [N], [m]
# how near the analysis of synthetic_session() comes to TRUE: its 0.5 deg and 0.3 N m of noise averaged over each
# direction's samples, and the moving average's blur where a turn begins and ends
ANGLE_TOLERANCE = 1.0  # [deg]
TORQUE_TOLERANCE = 0.25  # [N m]
STRAIGHT_TOLERANCE = 0.1  # [N m] for straight walking's torque, averaged over the most samples of any direction
PROFILE_DIGITS = 1e-4  # a profile file rounds its values to 4 decimals


def synthetic_session(kinds=("SL", "SR", "S", "SL", "SR"), gaps=True, seed=2, angles=None, angle_sd=None):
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
                # angle_sd: a slow sway of that sd (7 s period, which the 60-sample average keeps)
                sway = (angle_sd or {}).get(direction, 0.0) * math.sqrt(2.0) * math.sin(2 * math.pi * tt / 7.0)
                ang.append(angles[direction] + sway + 0.5 * rng.normal())
            for tt in np.arange(t, end, 0.005):
                tq_t.append(tt)
                tq.append(TRUE["torque"][direction] + 0.3 * rng.normal())
            t = end
    a_t, a_v = np.array(ang_t), np.array(ang)
    if gaps:  # two long gaps inside trials
        keep = ~(((a_t > 12.0) & (a_t < 12.6)) | ((a_t > 70.0) & (a_t < 70.5)))
        a_t, a_v = a_t[keep], a_v[keep]
    tq_t, tq = np.array(tq_t), np.array(tq)
    # a right hand pushing PUSH N at 0.3 m from the sensor's axis: the wrist counters PUSH * 0.3 throughout
    return {"angle": (a_t, a_v), "torque": (tq_t, tq), "grip": (tq_t, tq - LEVER * PUSH),
            "speed": (np.array(odom_t), np.array(speed)), "yaw_rate": (np.array(odom_t), np.array(rate))}


def test_analysis_recovers_the_session():
    r = analysis.analyse(synthetic_session())
    kinds = [t["type"] for t in r["trials"]]
    assert kinds == ["SL", "SR", "S", "SL", "SR"]  # gaps do not split trials
    for d in "LSR":
        assert r["table1"][d]["angle"][0] == pytest.approx(TRUE["angle"][d], abs=ANGLE_TOLERANCE)
        assert r["table1"][d]["torque"][0] == pytest.approx(TRUE["torque"][d], abs=TORQUE_TOLERANCE)
    assert r["table1"]["t_LS"]["t"] > 10 and r["table1"]["t_LS"]["p"] < 0.05
    assert r["table1"]["t_SR"]["t"] > 10 and r["table1"]["t_SR"]["p"] < 0.05
    assert r["table2"]["SL"]["mean"] > 0.8 and r["table2"]["SR"]["mean"] > 0.8
    assert r["table2"]["SL"]["trials"] == 2
    prof = calibration.profile_from(r)
    assert prof["angle_low_center"] < prof["angle_middle_center"] < prof["angle_high_center"]
    assert prof["angle_high_center"] == pytest.approx(TRUE["angle"]["L"], abs=ANGLE_TOLERANCE)
    gap = prof["angle_middle_center"] - prof["angle_low_center"]
    assert prof["angle_low_width"] == pytest.approx(gap / 3.0)
    assert prof["torque_negative_center"] < prof["torque_neutral_center"] < prof["torque_positive_center"]


def test_left_arm_profile_puts_the_left_turn_angle_low():
    # a left arm abducts when turning right (towards the impaired side)
    left_arm = {"L": 16.0, "S": 22.0, "R": 31.0}
    s = synthetic_session(angles=left_arm)
    prof = calibration.profile_from(analysis.analyse(s, side="left"))
    assert prof["side"] == "left"
    assert prof["angle_low_center"] == pytest.approx(left_arm["L"], abs=ANGLE_TOLERANCE)
    assert prof["angle_high_center"] == pytest.approx(left_arm["R"], abs=ANGLE_TOLERANCE)
    assert prof["torque_negative_center"] < 0 < prof["torque_positive_center"]  # torque is not mirrored
    with pytest.raises(analysis.AnalysisError, match="do not separate either turn"):
        calibration.profile_from(analysis.analyse(s, side="right"))
    with pytest.raises(analysis.AnalysisError, match="side"):
        analysis.analyse(s, side="both")


def test_analysis_refuses_sessions_it_cannot_calibrate():
    with pytest.raises(analysis.AnalysisError, match="no speed samples"):
        s = synthetic_session()
        s["speed"] = (np.empty(0), np.empty(0))
        analysis.analyse(s)
    r = analysis.analyse(synthetic_session(kinds=("SL", "S")))
    with pytest.raises(analysis.AnalysisError, match="no samples"):
        calibration.profile_from(r)  # no right turn in the session
    s = synthetic_session()
    s["speed"] = (s["speed"][0], np.zeros_like(s["speed"][1]))
    with pytest.raises(analysis.AnalysisError, match="no trial"):
        analysis.analyse(s)
    # means that ascend but lie closer together than the controller's smallest term width can separate
    r = analysis.analyse(synthetic_session())
    for k, v in (("L", 20.02), ("S", 20.0), ("R", 19.99)):
        r["table1"][k]["angle"] = (v, 1.0)
    with pytest.raises(analysis.AnalysisError, match="closer than the controller's smallest width"):
        calibration.profile_from(r)
    # a direction that separates on neither input: R's posture on the wrong side and no R twist
    for k, v in (("L", 26.0), ("S", 20.6), ("R", 21.0)):
        r["table1"][k]["angle"] = (v, 1.0)
    r["table1"]["R"]["torque"] = (r["table1"]["S"]["torque"][0] + 0.5, 1.0)
    with pytest.raises(analysis.AnalysisError, match="R separates neither by posture"):
        calibration.profile_from(r)


@pytest.mark.parametrize("rule", calibration.WIDTH_RULES)
@pytest.mark.parametrize("source", calibration.TORQUE_SOURCES)
def test_a_turn_posture_that_does_not_separate_leaves_that_turn_to_the_torque(rule, source):
    """Right turns with a posture above straight walking's (user 4's S 23.67, R 24.91 in one run): still a law,
    whose Low term straight walking and the right turns never prefer to Middle, so R steers by the torque; the
    notes name it. The other terms are those of a session whose R separates as L does."""
    r = analysis.analyse(synthetic_session(angles={"L": 31.0, "S": 23.67, "R": 24.91}, angle_sd={"S": 1.5}))
    p = calibration.profile_from(r, rule, source)
    assert p["notes"] and p["notes"][0].startswith("posture not used for R: ") and "%s torque alone" % source in p["notes"][0]
    assert re.search(r"S \d+\.\d\d is not above R \d+\.\d\d deg", p["notes"][0]), p["notes"]
    lo, mid = (p["angle_low_center"], p["angle_low_width"]), (p["angle_middle_center"], p["angle_middle_width"])
    assert lo[0] < mid[0] < p["angle_high_center"]
    assert lo[1] >= calibration.MIN_TERM_WIDTH and 0.0 <= lo[0]

    def mu(x, t):
        return np.exp(-0.5 * ((np.asarray(x) - t[0]) / t[1]) ** 2)
    for d in ("S", "R"):  # neither straight walking nor the right turns' own postures fire Low over Middle
        a = r["samples_raw"][d][:, 0]
        assert np.mean(mu(a, lo) > mu(a, mid)) == 0.0, d
    sd = r["table1"]["S"]["angle_raw"][1]
    x = np.linspace(0.0, 60.0, 60001)  # Low beats Middle only UNUSED_Z sds below Middle or further
    assert x[mu(x, lo) > mu(x, mid)].max() <= mid[0] - calibration.UNUSED_Z * min(sd, mid[1]) + 1e-6
    # the high side is calibrated as it would be with R mirroring L
    assert "notes" not in calibration.profile_from(
        analysis.analyse(synthetic_session(angles={"L": 31.0, "S": 23.67, "R": 16.34}, angle_sd={"S": 1.5})), rule, source)
    # the notes reach the profile YAML, never the controller's parameters
    text = calibration.profile_yaml(p, "x.bag", rule)
    assert "# Note: posture not used for R" in text and "notes" not in yaml.safe_load(text)


def test_the_notes_are_not_a_controller_parameter():
    pytest.importorskip("fuzzy_walker.cfg.FuzzyControllerConfig")  # generated by the build
    from fuzzy_walker import controllers
    r = analysis.analyse(synthetic_session(angles={"L": 31.0, "S": 23.67, "R": 24.91}, angle_sd={"S": 1.5}))
    p = calibration.profile_from(r, "spread", "grip")
    assert p["notes"] and "notes" not in controllers.fuzzy_params(p)


# ------------------------------------------------------------------ the spread rule and the grip terms

@pytest.mark.parametrize("m1,s1,m2,s2", [(0.0, 1.0, 4.0, 1.0), (20.0, 1.5, 27.0, 4.0), (20.0, 4.0, 27.0, 1.2),
                                         (-2.0, 0.4, 0.0, 0.9)])
def test_crossover_is_where_the_two_distributions_are_equally_likely(m1, s1, m2, s2):
    x = calibration.crossover(m1, s1, m2, s2)
    assert m1 < x < m2
    assert stats.norm.pdf(x, m1, s1) == pytest.approx(stats.norm.pdf(x, m2, s2), rel=1e-9)
    if s1 == s2:
        assert x == pytest.approx((m1 + m2) / 2)


def test_crossover_falls_back_to_equal_distance_in_sds_when_one_distribution_dominates():
    # the wide one is more likely everywhere between the means: no equal-likelihood point there
    assert all(stats.norm.pdf(x, 0.5, 5.0) > stats.norm.pdf(x, 0.0, 10.0) for x in np.linspace(0.0, 0.5, 11))
    x = calibration.crossover(0.0, 10.0, 0.5, 5.0)
    assert x == pytest.approx((0.0 * 5.0 + 0.5 * 10.0) / 15.0)


def gauss(x, c, w):
    return math.exp(-0.5 * ((x - c) / w) ** 2)


def test_spread_rule_terms_cross_at_the_equal_likelihood_points():
    r = analysis.analyse(synthetic_session(angle_sd={"S": 2.5}))
    prof = calibration.profile_from(r, width_rule="spread")
    t1 = r["table1"]
    middle = []
    sd_s = t1["S"]["angle_raw"][1]
    for lo, hi, a, b in (("low", "middle", "R", "S"), ("middle", "high", "S", "L")):
        # the spreads are the unsmoothed angle's; no crossover nearer Middle than 1.64 of its sd
        x = calibration.crossover(t1[a]["angle"][0], t1[a]["angle_raw"][1], t1[b]["angle"][0], t1[b]["angle_raw"][1])
        mid = t1["S"]["angle"][0]
        x = min(x, mid - 1.64 * sd_s) if a == "R" else max(x, mid + 1.64 * sd_s)
        mu = [gauss(x, prof["angle_%s_center" % n], prof["angle_%s_width" % n]) for n in (lo, hi)]
        assert mu[0] == pytest.approx(mu[1], rel=1e-3)  # the profile is rounded to 4 decimals
        middle.append(gauss(x, prof["angle_middle_center"], prof["angle_middle_width"]))
    # Middle is 0.5 at the nearer crossover and lower at the farther one
    assert max(middle) == pytest.approx(0.5, abs=1e-3) and min(middle) < 0.5
    # the outer terms are at least as wide as Middle, so they keep every posture beyond their crossover
    assert prof["angle_low_width"] >= prof["angle_middle_width"] - 1e-3
    assert prof["angle_high_width"] >= prof["angle_middle_width"] - 1e-3
    for a in np.linspace(prof["angle_high_center"], prof["angle_high_center"] + 30, 31):
        assert gauss(a, prof["angle_high_center"], prof["angle_high_width"]) > gauss(
            a, prof["angle_middle_center"], prof["angle_middle_width"])


def test_spread_rule_keeps_a_wide_straight_posture_in_middle():
    # straight walking spreads 2.5 deg: the paper's rule (a third of the gap) lets it reach into High and Low
    r = analysis.analyse(synthetic_session(angle_sd={"S": 2.5}))
    paper = calibration.profile_from(r)
    spread = calibration.profile_from(r, width_rule="spread")
    lo_p, hi_p = calibration.straight_misfires(r, paper)
    lo_s, hi_s = calibration.straight_misfires(r, spread)
    assert hi_p > 0.02 and lo_p > 0.02
    assert hi_s < hi_p / 2 and lo_s < lo_p / 2
    assert spread["angle_middle_width"] > paper["angle_middle_width"]
    # the same centres, or an outer one further out where the spread demands it
    assert spread["angle_middle_center"] == paper["angle_middle_center"]
    assert spread["angle_low_center"] <= paper["angle_low_center"]
    assert spread["angle_high_center"] >= paper["angle_high_center"]


def test_spread_rule_calibrates_a_turn_posture_that_does_not_separate_from_straight_walking():
    # right turns with the straight posture (0.05 deg apart): the paper's rule gives Low and Middle a width of
    # 0.017 deg each; the spread rule keeps straight walking in Middle and moves Low out beyond its spread
    r = analysis.analyse(synthetic_session(angles={"L": 31.0, "S": 22.0, "R": 21.95}, angle_sd={"S": 1.5}))
    paper = calibration.profile_from(r)
    spread = calibration.profile_from(r, width_rule="spread")
    assert paper["angle_middle_width"] < 0.1
    sd_s = r["table1"]["S"]["angle_raw"][1]
    assert spread["angle_low_center"] <= spread["angle_middle_center"] - 2 * 1.64 * sd_s + 1e-3
    lo, hi = calibration.straight_misfires(r, spread)
    assert lo < 0.08 and hi < 0.08, (lo, hi)
    assert calibration.straight_misfires(r, paper)[0] > 0.3


def test_grip_terms_are_the_relaxed_hand_and_the_deliberate_twist():
    r = analysis.analyse(synthetic_session())
    sensor = calibration.profile_from(r)
    grip = calibration.profile_from(r, torque_source="grip")
    assert sensor["torque_source"] == "sensor" and grip["torque_source"] == "grip"
    # on the grip torque a deliberate left twist at Middle turns left (the paper's table: Straight)
    assert grip["rule_middle_positive"] == 3 and "rule_middle_positive" not in sensor
    # under CC the straight-walking grip torque is the counter-torque -0.3 m x 12 N, not zero
    assert r["table1"]["S"]["grip"][0] == pytest.approx(TRUE["torque"]["S"] - LEVER * PUSH, abs=STRAIGHT_TOLERANCE)
    assert grip["torque_neutral_center"] == 0.0
    for term, d in (("positive", "L"), ("negative", "R")):
        assert grip["torque_%s_center" % term] == pytest.approx(TRUE["torque"][d] - TRUE["torque"]["S"],
                                                                abs=TORQUE_TOLERANCE)
    assert sensor["torque_neutral_center"] == pytest.approx(TRUE["torque"]["S"], abs=TORQUE_TOLERANCE)
    # the angle terms do not depend on the torque input
    for k in ("angle_low_center", "angle_middle_width", "angle_high_width"):
        assert grip[k] == sensor[k]
    # without a grip torque in the recording only the sensor terms can be calibrated
    s = synthetic_session()
    del s["grip"]
    r2 = analysis.analyse(s)
    assert "grip" not in r2["table1"]["S"]
    with pytest.raises(analysis.AnalysisError, match="no grip torque"):
        calibration.profile_from(r2, torque_source="grip")
    with pytest.raises(analysis.AnalysisError, match="width_rule"):
        calibration.profile_from(r, width_rule="thirds")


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
                m.push_force, m.yaw_torque, m.grip_torque = PUSH, v, v - LEVER * PUSH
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
    assert prof["angle_high_center"] == pytest.approx(TRUE["angle"]["L"], abs=ANGLE_TOLERANCE)
    assert prof["angle_low_center"] == pytest.approx(TRUE["angle"]["R"], abs=ANGLE_TOLERANCE)
    assert prof["torque_neutral_center"] == pytest.approx(TRUE["torque"]["S"], abs=TORQUE_TOLERANCE)
    # the same numbers as the library gives on the same data
    lib = calibration.profile_from(analysis.analyse(analysis.read_bag(bag)[0]))
    for k, v in lib.items():
        assert prof[k] == (pytest.approx(v, abs=PROFILE_DIGITS) if isinstance(v, float) else v)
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
