"""The reports' pieces on hand-made figures: the three-way tables, the improved controller's target verdicts, the
tables over seeds, the adaptation's summary and a participant's trial measured from what the walker recorded."""
import math

import numpy as np

from fuzzy_walker import controllers, metrics, tables
from fuzzy_walker.figures import COLOURS


def entry(abs_):
    return {"mean": -abs_, "sd": 0.5, "abs": abs_, "n": 100}


def figures(pc_abs, pc_err, pc_yaw_sd):
    t3 = {1: {("L", "CC"): entry(1.0), ("S", "CC"): entry(4.0), ("R", "CC"): entry(8.0)}}
    for d, v in zip("LSR", pc_abs):
        t3[1][(d, "PC-improved")] = entry(v)
    motion = {(1, task): {"CC": {"time": 10.0, "err": 0.10, "err_max": 0.3, "yaw_sd": 4.0},
                          "PC-improved": {"time": 11.0, "err": pc_err[task], "err_max": 0.4,
                                          "yaw_sd": pc_yaw_sd if task == "S" else 9.0}}
              for task in ("S", "SL", "SR")}
    return t3, motion


def verdicts(rows):
    return {target: (met, fig) for target, _, met, fig in rows}


def test_targets_met():
    t3, motion = figures((0.5, 0.4, 1.2), {"S": 0.12, "SL": 0.15, "SR": 0.05}, 3.0)
    v = verdicts(tables.targets(t3, motion, {}, [1], "PC-improved"))
    assert all(met for met, _ in v.values()), v
    assert v["S |wrist torque| reduced >= 80 %"][1] == "90.0 %"
    assert v["R |wrist torque| reduced >= 80 %"][1] == "85.0 %"


def test_each_target_can_miss():
    # S reduced 75 %, L made worse, SL path 0.06 m worse than CC's, S yaw-rate sd above CC's, one trial missed
    t3, motion = figures((1.5, 1.0, 1.2), {"S": 0.10, "SL": 0.16, "SR": 0.10}, 4.5)
    v = verdicts(tables.targets(t3, motion, {(1, "PC-improved"): 1}, [1], "PC-improved"))
    assert v["every trial completes"] == (False, "1 not completed")
    assert v["path error <= CC + 0.05 m"][0] is False and "SL" in v["path error <= CC + 0.05 m"][1]
    assert v["S |wrist torque| reduced >= 80 %"] == (False, "75.0 %")
    assert v["R |wrist torque| reduced >= 80 %"][0] is True
    assert v["L |wrist torque| reduced > 0"] == (False, "-50.0 %")
    assert v["S yaw-rate sd below CC's"][0] is False


def test_a_variant_without_trials_misses_every_target():
    t3, motion = figures((float("nan"),) * 3, {"S": math.nan, "SL": math.nan, "SR": math.nan}, math.nan)
    for task in motion:
        del motion[task]["PC-improved"]
    rows = tables.targets(t3, motion, {(1, "PC-improved"): 9}, [1], "PC-improved")
    assert not any(met for _, _, met, _ in rows)


def test_three_way_tables_have_a_column_per_controller():
    t3, motion = figures((0.5, 0.4, 1.2), {"S": 0.12, "SL": 0.15, "SR": 0.05}, 3.0)
    for d, v in zip("LSR", (0.9, 2.0, 4.0)):
        t3[1][(d, "PC-paper")] = entry(v)
    ctrls = ("CC", "PC-paper", "PC-improved")
    table = tables.format_table3(t3, ctrls)
    head = [ln for ln in table.splitlines() if ln.startswith("| User")][0]
    assert head.count("|") - 1 == 1 + 9 + 2
    row = table.splitlines()[-1]
    assert "10.0 % / 50.0 % / 50.0 %" in row and "50.0 % / 90.0 % / 85.0 %" in row
    m = tables.format_motion(motion, ctrls)
    assert "PC-paper time" in m and "PC-improved yaw-rate sd" in m and "n/a" in m  # PC-paper has no motion


def summary(seed, pc_s_abs, not_completed=0):
    t3, motion = figures((0.5, pc_s_abs, 1.2), {"S": 0.12, "SL": 0.15, "SR": 0.05}, 3.0)
    rows = tables.targets(t3, motion, {(1, "PC-improved"): not_completed}, [1], "PC-improved")
    return {"seed": seed, "users": [1], "tasks": ["S", "SL", "SR"], "repetitions": 1,
            "controllers": ["CC", "PC-improved"],
            "table3": {"1": {"%s-%s" % k: v for k, v in t3[1].items()}},
            "motion": {"%s-%s" % k: v for k, v in motion.items()},
            "not_completed_by": {"1-PC-improved": not_completed} if not_completed else {},
            "safety": {"1-CC": {"ok": 0.9, "no_hand": 0.1}, "1-PC-improved": {"ok": 0.95, "no_hand": 0.05}},
            "targets": {"PC-improved": [{"target": t, "user": u, "met": m, "figure": f} for t, u, m, f in rows]}}


def test_seeds_aggregate_to_mean_and_sd():
    agg = metrics.aggregate([summary(1, 0.4), summary(2, 0.8, not_completed=1)])
    a = agg[(1, "PC-improved")]
    assert a["reduction"]["S"] == [90.0, 80.0]
    assert a["completed"] == 5 and a["trials"] == 6
    assert a["ok"] == [95.0, 95.0]
    text = tables.format_seeds(agg, [1, 2])
    assert "| 1 | PC-improved | 50.0 ± 0.0 | 85.0 ± 7.1 | 85.0 ± 0.0 |" in text
    assert "5/6" in text
    assert "seed 2: every trial completes (1 not completed)" in text
    assert "seed 1" not in text.split("Targets missed:")[1]
    assert agg[(1, "CC")]["completed"] == 6
    # the verdict per target: seed 2 did not complete every trial
    assert "**Targets of PC-improved**" in text
    assert "| every trial completes | 1/2 **missed** |" in text
    assert "| S \\|wrist torque\\| reduced >= 80 % | 2/2 |" in text


def test_every_variant_has_a_place_and_a_colour():
    for v in ["CC"] + list(controllers.BASELINES) + list(controllers.VARIANTS):
        assert v in controllers.ORDER and v in COLOURS, v
    names = set(controllers.BASELINES) | set(controllers.VARIANTS)
    assert set(controllers.ABLATION.split(",")) <= names and set(controllers.DEFAULT.split(",")) <= names
    # CC-grip is CC on the grip torque and nothing else; it is in the main job's comparison and the ablation
    assert controllers.BASELINES["CC-grip"] == dict(controllers.CONVENTIONAL, torque_source="grip")
    assert "CC-grip" in controllers.DEFAULT.split(",") and "CC-grip" in controllers.ABLATION.split(",")
    assert controllers.fuzzy(["CC-grip", "PC-paper"]) == ["PC-paper"]
    # the ablation has each change on its own and all together, against the paper's law
    paper = controllers.VARIANTS["PC-paper"]
    assert paper == controllers.Variant("paper", "sensor", False, controllers.DEFAULT_ABDUCTION_WINDOW, 0.0)
    alone = {v: [f for f in controllers.Variant._fields if getattr(controllers.VARIANTS[v], f) != getattr(paper, f)]
             for v in ("PC-grip", "PC-spread", "PC-adapt")}
    assert alone == {"PC-grip": ["source"], "PC-spread": ["rule"], "PC-adapt": ["adapt"]}
    assert controllers.VARIANTS["PC-all"] == controllers.Variant("spread", "grip", True, controllers.DEFAULT_ABDUCTION_WINDOW, 0.0)


class State:
    def __init__(self, adaptation, offset, adapting):
        self.adaptation, self.middle_offset_deg, self.adapting = adaptation, offset, adapting


def test_adaptation_summary_reads_the_controller_states():
    assert metrics.adaptation_summary([(0.0, State(False, 0.0, False))]) is None  # off: nothing to report
    states = [(0.0, State(False, 0.0, False)), (1.0, State(True, 0.5, True)), (2.0, State(True, -1.5, False)),
              (3.0, State(True, 1.0, True)), (4.0, State(True, 1.2, False))]
    a = metrics.adaptation_summary(states)
    assert a == {"final_offset": 1.2, "max_offset": 1.5, "learning": 0.5}
    text = tables.format_adaptation({(3, "PC-all"): a})
    assert "| 3 | PC-all | +1.20 | 1.50 | 50 % |" in text
    assert tables.format_adaptation({}) == ""


# A recorded trial is measured on its 50 Hz odometry samples (DT), through the 0.5 s smoothing of its yaw rate and
# speed that labels the turns and finds the start of the motion; so the measures are good to about a sample and
# the smoothing's reach:
DT = 0.02  # [s] the odometry's sample interval
POSE_TOLERANCE = 0.1  # [m] the Euler-integrated path against the course's corners and its finish line
YAW_TOLERANCE = 1.0  # [deg] of the quarter turn, integrated at DT
TURN_TIME = (2.5, 3.5)  # [s] labelled L: the pi s of turning, widened or cut by up to the smoothing's reach
COMPLETION_TOLERANCE = 0.2  # [s] from the first sample above the moving speed to the finish line


def _odom(t, x, y, yaw, v, w):
    from types import SimpleNamespace as N
    return (t, N(pose=N(pose=N(position=N(x=x, y=y), orientation=N(z=math.sin(yaw / 2), w=math.cos(yaw / 2)))),
                 twist=N(twist=N(linear=N(x=v), angular=N(z=w)))))


def test_a_real_trial_is_measured_from_odometry_and_the_grip_torque():
    """A participant's SL trial as the walker measures it: 1 s standing, 4 m straight at 0.5 m/s from a start
    pose that is not the origin, a quarter turn left at 0.5 rad/s, then 4.2 m (past the finish line): the pose is
    taken relative to the start, the turn is labelled L from the yaw rate, the course is finished, and the torque
    is the grip's."""
    import math as m
    from types import SimpleNamespace as N
    dt, odom, handle, cmd = DT, [], [], []
    x, y, yaw, t = 3.0, -2.0, m.radians(30), 0.0
    segments = [(1.0, 0.0, 0.0), (8.0, 0.5, 0.0), (m.pi, 0.0, 0.5), (8.4, 0.5, 0.0), (1.0, 0.0, 0.0)]
    for dur, v, w in segments:
        for _ in range(int(round(dur / dt))):
            odom.append(_odom(t, x, y, yaw, v, w))
            handle.append((t, N(grip_torque=1.5 if w else -0.2, yaw_torque=9.0)))
            cmd.append((t, N(twist=N(angular=N(z=w)))))
            x, y, yaw, t = x + v * m.cos(yaw) * dt, y + v * m.sin(yaw) * dt, yaw + w * dt, t + dt
    d = metrics.trial_from_recording(handle, odom, cmd, "SL", "PC", "P07")
    assert abs(d["x"][-1] - 4.0) < POSE_TOLERANCE and abs(d["y"][-1] - 4.2) < POSE_TOLERANCE  # from the start pose
    assert abs(m.degrees(d["yaw"][-1]) - 90.0) < YAW_TOLERANCE
    assert np.abs(d["path_error"][d["steady"]]).max() < POSE_TOLERANCE
    turning = d["phase"] == "L"
    assert TURN_TIME[0] < turning.sum() * dt < TURN_TIME[1]
    # the grip torque, not the sensor's (the 0.5 s yaw-rate smoothing labels a few samples either side as L too)
    assert set(d["wrist"][turning & d["steady"]]) == {1.5, -0.2}
    assert np.median(d["wrist"][turning & d["steady"]]) == 1.5
    assert abs(d["completion_time"] - (8.0 + m.pi + 8.0)) < COMPLETION_TOLERANCE
    e = metrics.table3_entry({("SL", 1): d}, "L")
    assert 1.3 < e["mean"] <= 1.5 and e["n"] > 100
    sensor = metrics.trial_from_recording(handle, odom, cmd, "SL", "PC", "P07", torque="sensor")
    assert set(sensor["wrist"][sensor["steady"]]) == {9.0}


def test_non_finite_samples_of_a_real_trial_are_dropped_not_spread():
    """A NaN in the odometry, the torque or the command drops that sample; the trial's figures stay finite."""
    from types import SimpleNamespace as N
    odom, handle, cmd = [], [], []
    for i in range(800):  # 16 s straight at 0.5 m/s after 1 s standing
        t = i * DT
        v = 0.5 if t >= 1.0 else 0.0
        x = max(0.0, t - 1.0) * 0.5
        bad = i % 97 == 50
        odom.append(_odom(t, float("nan") if bad else x, 0.0, 0.0, v, float("nan") if bad else 0.0))
        handle.append((t, N(grip_torque=float("nan") if bad else -0.3, yaw_torque=0.0)))
        cmd.append((t, N(twist=N(angular=N(z=float("nan") if bad else 0.01 * (i % 3))))))
    d = metrics.trial_from_recording(handle, odom, cmd, "S", "CC", "P07")
    assert np.isfinite(d["path_error"]).all() and np.isfinite(d["yaw_rate_sd"])
    assert np.isfinite(d["completion_time"]) and abs(d["completion_time"] - 10.0) < COMPLETION_TOLERANCE
    assert set(d["wrist"][d["steady"]]) == {-0.3}
    assert metrics.trial_from_recording([(0.0, N(grip_torque=float("nan"), yaw_torque=0.0))], odom, cmd, "S", "CC",
                                       "P07") is None  # no usable torque at all
