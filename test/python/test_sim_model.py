"""The virtual one-handed user, the courses, the simulated camera and the skeleton geometry (ROS-free)."""
import math
import os
import sys

import numpy as np
import pytest
import yaml

from fuzzy_walker.paths import package_file
from fuzzy_walker.sim import model
from fuzzy_walker.sim.camera import SimCamera
from fuzzy_walker.sim.skeleton import abduction_of, body18

CFG = yaml.safe_load(open(package_file("config", "sim", "virtual_users.yaml")))


def user(uid=5, task="S", ctrl="CC", seed=1):
    return model.VirtualUser(CFG["users"][uid], CFG["common"], CFG["handle_offset"], task, ctrl, seed)


def test_one_handed_push_makes_a_counter_clockwise_torque_of_push_times_offset():
    assert model.unintended_torque(10.0, 0.3) == pytest.approx(3.0)
    assert model.unintended_torque(0.0, 0.3) == 0.0
    u = user(ctrl="PC")
    for k in range(1000):  # 10 s on a walker that stays on the line
        o = u.step(k * 0.01, (0.03 * k * 0.01, 0.0, 0.0), 0.01)
        assert o["unintended_torque"] == pytest.approx(CFG["handle_offset"] * o["push_force"])
        assert o["handle_torque"] == pytest.approx(o["unintended_torque"] + o["wrist_torque"])
    assert o["unintended_torque"] > 0.0  # a right-hand push turns the walker left


def test_conventional_user_counters_the_unintended_torque_on_a_straight_path():
    u = user(uid=1, ctrl="CC")
    wrist, unint = [], []
    for k in range(1500):
        t = k * 0.01
        o = u.step(t, (0.3 * t, 0.0, 0.0), 0.01)
        if t > 3.0:
            wrist.append(o["wrist_torque"])
            unint.append(o["unintended_torque"])
    # the walker goes straight, so the handle torque the user leaves is small and the wrist carries the rest
    assert np.mean(wrist) == pytest.approx(-np.mean(unint), rel=0.1)
    assert abs(np.mean(np.array(wrist) + np.array(unint))) < 0.3


def test_proposed_controller_user_leaves_the_wrist_relaxed_when_the_walker_obeys():
    u = user(uid=1, ctrl="PC")
    wrist = [u.step(k * 0.01, (0.3 * k * 0.01, 0.0, 0.0), 0.01)["wrist_torque"] for k in range(1500)]
    assert abs(np.mean(wrist[300:])) < 0.2


def test_push_ramps_up_and_releases_after_the_finish():
    u = user(uid=2, ctrl="CC")
    o0 = u.step(0.0, (0.0, 0.0, 0.0), 0.01)
    assert o0["push_force"] == pytest.approx(0.0)
    t = 0.0
    x = 0.0
    released = None
    while t < 40.0:
        t += 0.01
        x = min(x + 0.005, 6.0)
        o = u.step(t, (x, 0.0, 0.0), 0.01)
        if o["released"]:
            released = t
            break
    assert released is not None
    assert o["push_force"] == 0.0 and o["wrist_torque"] == 0.0


def test_abduction_follows_table_one_for_straight_walking():
    u = user(uid=4, ctrl="CC", seed=3)
    angles = [u.step(k * 0.01, (0.3 * k * 0.01, 0.0, 0.0), 0.01)["abduction_deg"] for k in range(60000)]
    mu, sd = CFG["users"][4]["angle"]["S"]
    assert np.mean(angles) == pytest.approx(mu, abs=0.6)
    assert np.std(angles) == pytest.approx(sd, rel=0.15)


def test_posture_drift_is_off_by_default_and_moves_every_posture_when_set():
    def straight_mean(u, t0, t1):
        return np.mean([u.step(k * 0.01, (0.3 * k * 0.01, 0.0, 0.0), 0.01)["abduction_deg"]
                        for k in range(int(t0 * 100), int(t1 * 100))])
    mu = CFG["users"][4]["angle"]["S"][0]
    assert straight_mean(user(uid=4, seed=3), 0, 600) == pytest.approx(mu, abs=0.6)
    # 3 deg at the start, 2 deg/min on: the last minute of ten sits near 3 + 19 deg
    mu = CFG["users"][5]["angle"]["S"][0]  # user 5: the smallest spread, so a minute's mean is sharp
    drifting = model.VirtualUser(CFG["users"][5], CFG["common"], CFG["handle_offset"], "S", "CC", 3,
                                 posture_offset=3.0, posture_drift=2.0 / 60.0)
    assert straight_mean(drifting, 0, 540) == pytest.approx(mu + 3.0 + 9.0, abs=0.3)
    assert np.mean([drifting.step(k * 0.01, (0.3 * k * 0.01, 0.0, 0.0), 0.01)["abduction_deg"]
                    for k in range(54000, 60000)]) == pytest.approx(mu + 3.0 + 19.0, abs=0.3)
    for side, intent in (("L", 1.0), ("R", -1.0)):  # the turning postures move with it
        assert drifting.abduction_for(intent, 0.0) == pytest.approx(
            CFG["users"][5]["angle"][side][0] + 3.0 + 2.0 / 60.0 * drifting.elapsed)


def test_abduction_intent_maps_onto_the_turn_means():
    u = user(uid=5)
    for side, intent in (("L", 1.0), ("R", -1.0), ("S", 0.0)):
        assert u.abduction_for(intent, 0.0) == pytest.approx(CFG["users"][5]["angle"][side][0])
    assert u.abduction_for(1.0, 1.0) - u.abduction_for(1.0, 0.0) == pytest.approx(CFG["users"][5]["angle"]["L"][1])


def test_same_seed_same_user_different_seed_different_noise():
    def run(seed):
        u = user(seed=seed)
        return [u.step(k * 0.01, (0.002 * k, 0.0, 0.0), 0.01)["abduction_deg"] for k in range(300)]
    assert run(7) == run(7)
    assert run(7) != run(8)


def test_course_projection_and_turn_phase():
    c = model.Course("SR")
    assert c.length == pytest.approx(8.0)
    s, lat = c.project(2.0, 0.5)
    assert s == pytest.approx(2.0) and lat == pytest.approx(0.5)  # left of the first leg is positive
    s, lat = c.project(4.2, -2.0)
    assert s == pytest.approx(6.0) and lat == pytest.approx(0.2)  # heading -y: +x is to its left
    state = "before"
    d, state = c.phase(2.0, 0.0, state)
    assert d == "S"
    d, state = c.phase(3.2, -0.1, state)
    assert d == "R" and state == "turning"
    d, state = c.phase(4.5, math.radians(-80.0), state)
    assert d == "S" and state == "after"
    # a walker that cuts the corner still gets a turn phase
    d, state = c.phase(5.5, math.radians(-20.0), "before")
    assert d == "R"
    with pytest.raises(ValueError):
        model.Course("zigzag")
    with pytest.raises(ValueError):
        model.VirtualUser(CFG["users"][1], CFG["common"], 0.3, "S", "XX", 1)


def test_camera_latency_order_noise_and_dropouts():
    cam = SimCamera(np.random.default_rng(4), rate=30.0, latency=(0.06, 0.1), noise=0.01, drop_probability=0.1,
                    burst_probability=0.0)
    truth = body18(25.0)
    frames, t = [], 0.0
    while t < 200.0:
        if cam.due(t):
            cam.capture(t, truth)
        for stamp, joints in cam.ready(t):
            frames.append((t, stamp, joints))
        t += 0.001
    lat = np.array([a - b for a, b, _ in frames])
    assert lat.min() >= 0.06 - 1e-9 and lat.max() <= 0.1 + 0.002
    stamps = [b for _, b, _ in frames]
    assert stamps == sorted(stamps)
    assert cam.dropped / cam.captured == pytest.approx(0.1, abs=0.02)
    err = np.concatenate([(j - truth).ravel() for _, _, j in frames])
    assert np.std(err) == pytest.approx(0.01, rel=0.05)
    with pytest.raises(ValueError):
        SimCamera(np.random.default_rng(0), rate=0.0)


def test_camera_bursts_lose_the_person_for_a_while():
    cam = SimCamera(np.random.default_rng(5), drop_probability=0.0, burst_probability=0.01, burst_duration=(0.3, 0.3))
    got, t = [], 0.0
    while t < 300.0:
        if cam.due(t):
            cam.capture(t, body18(20.0))
        got += [s for s, _ in cam.ready(t)]
        t += 0.005
    gaps = np.diff(got)
    assert gaps.max() >= 0.3 and np.sum(gaps > 0.25) > 10


@pytest.mark.parametrize("angle", [5.0, 20.34, 27.17, 39.06, 80.0])
def test_skeleton_has_the_requested_abduction(angle):
    assert abduction_of(body18(angle)) == pytest.approx(angle, abs=1e-9)
    tall = body18(angle, {"shoulder_height": 1.55, "upper_arm": 0.34, "hip_height": 1.02})
    assert abduction_of(tall) == pytest.approx(angle, abs=1e-9)


@pytest.mark.parametrize("angle", [12.0, 30.0, 45.0])
def test_left_arm_skeleton_abducts_the_left_arm_outwards(angle):
    j = body18(angle, side="left")
    assert abduction_of(j, "left") == pytest.approx(angle, abs=1e-9)
    assert j[6][1] > j[5][1]  # the left elbow moves out to +y (the user's left)
    # the right (impaired) arm hangs by the side, as the left one does for a right-arm user, whatever the angle
    assert abduction_of(j, "right") == pytest.approx(abduction_of(body18(60.0, side="left"), "right"))
    assert abduction_of(j, "right") == pytest.approx(abduction_of(body18(angle), "left"))
    with pytest.raises(ValueError):
        body18(angle, side="both")


def _fingerprint(**kw):
    """Sums of wrist torque, handle torque and abduction over 20 s of SL for users 1 and 5 under CC and PC."""
    out = []
    for uid in (1, 5):
        for ctrl in ("CC", "PC"):
            u = model.VirtualUser(CFG["users"][uid], CFG["common"], CFG["handle_offset"], "SL", ctrl, 7, **kw)
            s = [0.0, 0.0, 0.0]
            for k in range(2000):
                t = k * 0.01
                o = u.step(t, (0.3 * t, 0.02 * math.sin(t), 0.05 * math.sin(0.5 * t)), 0.01)
                s[0] += o["wrist_torque"]
                s[1] += o["handle_torque"]
                s[2] += o["abduction_deg"]
            out.append(s)
    return out


# the model before the scenarios (grip offset, the lever the controller reads, the wrist's strength) were added
BEFORE_SCENARIOS = [[752.3789258300774, 8497.309594293456, 40887.23037874296],
                    [4975.41706450926, 12720.34773297262, 40887.23037874296],
                    [4238.3109843171615, 8341.968278801485, 63433.459339996894],
                    [4975.41706450926, 9079.074358993577, 63433.459339996894]]


def test_the_scenarios_change_nothing_when_off():
    for fp in (_fingerprint(), _fingerprint(grip_offset=0.0, read_lever=None, max_wrist=None)):
        assert np.allclose(fp, BEFORE_SCENARIOS, rtol=1e-9, atol=0.0)
    assert not np.allclose(_fingerprint(grip_offset=0.03), BEFORE_SCENARIOS, rtol=1e-6)


def _straight(ctrl="CC", **kw):
    u = model.VirtualUser(CFG["users"][1], CFG["common"], CFG["handle_offset"], "S", ctrl, 1, **kw)
    rows = [u.step(k * 0.01, (0.3 * k * 0.01, 0.0, 0.0), 0.01) for k in range(1500)]
    return rows[300:]  # after the ramp


def test_grip_offset_lengthens_the_push_lever_and_the_cc_grip_user_counters_only_the_residue():
    e = 0.04
    d = CFG["handle_offset"]
    for o in _straight(grip_offset=e):
        assert o["unintended_torque"] == pytest.approx((d + e) * o["push_force"])
    # under CC the learnt feed-forward counters all of the lever the sensor's torque holds
    cc = _straight(grip_offset=e)
    assert np.mean([o["wrist_torque"] for o in cc]) == pytest.approx(-np.mean([o["unintended_torque"] for o in cc]),
                                                                    rel=0.1)
    # under CC-grip (the grip torque at the configured point d) only the residue e F is there to counter
    grip = _straight(grip_offset=e, read_lever=e)
    push = np.mean([o["push_force"] for o in grip])
    assert np.mean([o["wrist_torque"] for o in grip]) == pytest.approx(-e * push, abs=0.15)
    exact = _straight(read_lever=0.0)  # the hand at the configured point: nothing to counter
    assert abs(np.mean([o["wrist_torque"] for o in exact])) < 0.15


def test_a_weaker_wrist_is_clipped_at_its_strength():
    rows = _straight(max_wrist=1.0)
    assert max(abs(o["wrist_torque"]) for o in rows) <= 1.0
    assert min(o["wrist_torque"] for o in rows) == pytest.approx(-1.0)  # user 1 needs ~4 N m to counter the push
    with pytest.raises(ValueError):
        _straight(max_wrist=float("nan"))
