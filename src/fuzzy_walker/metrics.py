"""Per-trial measures of a walk and their summaries: the wrist torque per direction of movement (Table III), the
motion, the safety rules in force and the stops, what the online adaptation did, and the figures of several
seeds side by side. From the simulation's truth (trials_from) or from what the walker recorded of a participant
(trial_from_recording): both give a trial as the same dict, so every table and figure is the same code.
"""
import math

import numpy as np

from fuzzy_walker import analysis
from fuzzy_walker.sim import model

DIRECTIONS = {"L": "SL", "S": "S", "R": "SR"}  # direction of movement -> the task it is measured in


# ------------------------------------------------------------------ per-trial metrics from the simulation truth

def trials_from(sim_msgs, cmd_msgs=()):
    """Group sim/user messages into trials keyed (task, repetition); attach cmd/safe yaw rates by time."""
    trials = {}
    for t, m in sim_msgs:
        trials.setdefault((m.task, m.repetition), []).append((t, m))
    cmd_t = np.array([t for t, _ in cmd_msgs])
    cmd_w = np.array([math.degrees(m.twist.angular.z) for _, m in cmd_msgs])
    out = {}
    for key, rows in trials.items():
        rows.sort(key=lambda r: r[0])
        tt = np.array([r[0] for r in rows])
        f = lambda name: np.array([getattr(r[1], name) for r in rows])  # noqa: E731
        d = {"t": tt - tt[0], "stamp": tt, "wrist": f("wrist_torque"), "handle": f("handle_torque"),
             "push": f("push_force"), "phase": f("phase"), "x": f("x"), "y": f("y"), "yaw": f("yaw"),
             "progress": f("progress"), "path_error": f("path_error"), "released": f("released"),
             "abduction": f("abduction_deg"), "controller": rows[0][1].controller, "task": key[0],
             "user": rows[0][1].user}
        course = model.Course(key[0])
        done = np.flatnonzero(d["progress"] >= course.length)
        d["completion_time"] = float(d["t"][done[0]]) if len(done) else float("nan")
        # steady state: the push has built up and the user has not reached the end
        steady = (d["t"] >= 2.0) & (d["progress"] < course.length - 0.3)
        d["steady"] = steady
        if len(cmd_t):
            sel = (cmd_t >= tt[0] + 2.0) & (cmd_t <= (tt[done[0]] if len(done) else tt[-1]))
            d["yaw_rate_sd"] = float(np.std(cmd_w[sel], ddof=1)) if sel.sum() > 1 else float("nan")
        else:
            d["yaw_rate_sd"] = float("nan")
        out[key] = d
    return out


# ------------------------------------------------------------------ per-trial metrics from a real recording

def trial_from_recording(handle, odom, cmd, task, controller, user, torque="grip"):
    """One trial of a participant from what the walker measured: ft/handle, base/odom and cmd/safe as
    (time, message) lists. The same fields as trials_from gives from the simulation's truth, so the tables and
    figures are the same code, with these differences, because there is no ground truth:
    - the wrist torque is ft/handle's grip_torque (torque='grip') or the sensor's yaw torque ('sensor');
    - the direction of movement (phase) is labelled from the odometry's yaw rate, as the analysis does;
    - the pose is the odometry's, relative to the pose at the start mark, and the path error is measured
      against the paper's course for the task laid out from there (so only as good as the odometry and the
      course on the floor);
    - steady state is from 2 s after the walker starts moving until it stops or crosses the finish line."""
    moving_speed, turn_rate = analysis.DEFAULTS["moving_speed"], analysis.DEFAULTS["turn_rate"]
    field = "grip_torque" if torque == "grip" else "yaw_torque"
    # a non-finite sample is dropped, as the analysis drops it (read_bag): it says nothing about the trial
    handle = [(t, m) for t, m in handle if math.isfinite(getattr(m, field))]
    odom = [(t, m) for t, m in odom if all(math.isfinite(v) for v in (
        m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.orientation.z, m.pose.pose.orientation.w,
        m.twist.twist.linear.x, m.twist.twist.angular.z))]
    cmd = [(t, m) for t, m in cmd if math.isfinite(m.twist.angular.z)]
    if not handle or not odom:
        return None
    ht = np.array([t for t, _ in handle])
    hw = np.array([getattr(m, field) for _, m in handle])
    ot = np.array([t for t, _ in odom])
    ox = np.array([m.pose.pose.position.x for _, m in odom])
    oy = np.array([m.pose.pose.position.y for _, m in odom])
    oyaw = np.array([2.0 * math.atan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w) for _, m in odom])
    ov = np.array([m.twist.twist.linear.x for _, m in odom])
    ow = np.array([m.twist.twist.angular.z for _, m in odom])
    # on the odometry's samples (50 Hz, like the paper's recording): the torque held from the newest sample
    idx = np.clip(np.searchsorted(ht, ot, side="right") - 1, 0, len(ht) - 1)
    wrist = np.where(np.abs(ot - ht[idx]) <= 0.25, hw[idx], np.nan)
    c, s_ = math.cos(oyaw[0]), math.sin(oyaw[0])
    dx, dy = ox - ox[0], oy - oy[0]
    x, y = c * dx + s_ * dy, -s_ * dx + c * dy
    yaw = np.unwrap(oyaw - oyaw[0])
    course = model.Course(task)
    proj = [course.project(a, b) for a, b in zip(x, y)]
    progress = np.array([p[0] for p in proj])
    path_error = np.array([p[1] for p in proj])
    k = max(1, int(round(0.5 * len(ot) / max(1e-9, ot[-1] - ot[0])))) if len(ot) > 1 else 1  # 0.5 s
    w_s = np.convolve(ow, np.ones(k) / k, mode="same")
    phase = np.where(w_s > turn_rate, "L", np.where(w_s < -turn_rate, "R", "S"))
    moving = np.abs(np.convolve(ov, np.ones(k) / k, mode="same")) > moving_speed
    t = ot - ot[0]
    if moving.any():
        first, last = np.flatnonzero(moving)[[0, -1]]
        # the centred smoothing crosses the threshold a little before the walker does: the start is the first
        # unsmoothed sample above it from there
        above = np.flatnonzero(np.abs(ov[first:]) > moving_speed)
        first = first + (int(above[0]) if len(above) else 0)
        done = np.flatnonzero(progress >= course.length)
        finish = done[0] if len(done) else last
        steady = (t >= t[first] + 2.0) & (np.arange(len(t)) <= min(finish, last)) & np.isfinite(wrist)
        completion = float(t[done[0]] - t[first]) if len(done) else float("nan")
        t_lo, t_hi = ot[first] + 2.0, ot[min(finish, last)]
    else:
        steady = np.zeros(len(t), dtype=bool)
        completion, t_lo, t_hi = float("nan"), ot[-1], ot[-1]
    cmd_t = np.array([tt for tt, _ in cmd])
    cmd_w = np.array([math.degrees(m.twist.angular.z) for _, m in cmd])
    sel = (cmd_t >= t_lo) & (cmd_t <= t_hi) if len(cmd_t) else np.zeros(0, dtype=bool)
    return {"t": t, "stamp": ot, "wrist": wrist, "push": np.full(len(t), np.nan), "phase": phase, "x": x, "y": y,
            "yaw": yaw, "progress": progress, "path_error": path_error, "steady": steady,
            "completion_time": completion, "controller": controller, "task": task, "user": user,
            "yaw_rate_sd": float(np.std(cmd_w[sel], ddof=1)) if sel.sum() > 1 else float("nan")}


# ------------------------------------------------------------------ over the trials of one user and controller

def table3_entry(trials, direction):
    """Wrist torque samples of one direction of movement over all repetitions of its task."""
    task = DIRECTIONS[direction]
    vals = []
    for (tk, _), d in trials.items():
        if tk != task:
            continue
        sel = d["steady"] & (d["phase"] == direction)
        vals.append(d["wrist"][sel])
    v = np.concatenate(vals) if vals else np.empty(0)
    if len(v) < 2:
        return {"mean": float("nan"), "sd": float("nan"), "abs": float("nan"), "n": int(len(v))}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)), "abs": float(np.abs(v).mean()), "n": int(len(v))}


def reduction(cc, pc):
    """1 - |tau|PC / |tau|CC [%] of two table3_entry()s; NaN when CC has no torque or PC no figure."""
    return 100.0 * (1.0 - pc["abs"] / cc["abs"]) if cc["abs"] > 0 and np.isfinite(pc["abs"]) else float("nan")


def motion_metrics(trials):
    """{task: {'time', 'err', 'err_max', 'yaw_sd'}} averaged over repetitions."""
    out = {}
    for (task, _), d in trials.items():
        out.setdefault(task, []).append(d)
    res = {}
    for task, ds in out.items():
        res[task] = {"time": float(np.nanmean([d["completion_time"] for d in ds])),
                     "err": float(np.mean([np.abs(d["path_error"][d["steady"]]).mean() for d in ds if d["steady"].any()])),
                     "err_max": float(np.max([np.abs(d["path_error"][d["steady"]]).max() for d in ds if d["steady"].any()])),
                     "yaw_sd": float(np.nanmean([d["yaw_rate_sd"] for d in ds]))}
    return res


def safety_fractions(msgs):
    """Share of the session each safety rule was in force, from safety/state (published on every change)."""
    if len(msgs) < 2:
        return {}
    spans = {}
    for (t0, m), (t1, _) in zip(msgs, msgs[1:]):
        spans[m.rule] = spans.get(m.rule, 0.0) + (t1 - t0)
    total = msgs[-1][0] - msgs[0][0]
    return {k: v / total for k, v in sorted(spans.items(), key=lambda kv: -kv[1])} if total > 0 else {}


# the rules that stop the walker (vision_degraded only slows it; ok is ok)
STOP_RULES = ("unconfigured", "estop", "base_fault", "ft_stale", "ft_unhealthy", "no_hand", "contact_doubtful",
              "bad_command")


def false_stops(trials, safety_msgs):
    """Stops while a virtual user walks: a stopping rule coming into force between the end of the push's
    ramp-up (2 s into the trial) and the finish line, where nothing but a fault should stop the walker.
    A list of (task, repetition, seconds into the trial, rule)."""
    out = []
    prev = None
    entries = []
    for t, m in safety_msgs:
        if m.rule in STOP_RULES and m.rule != prev:
            entries.append((t, m.rule))
        prev = m.rule
    for (task, rep), d in sorted(trials.items()):
        start = d["stamp"][0] + 2.0
        done = np.flatnonzero(d["progress"] >= model.Course(task).length)
        end = d["stamp"][done[0]] if len(done) else d["stamp"][-1]
        out += [(task, rep, round(t - d["stamp"][0], 2), rule) for t, rule in entries if start <= t <= end]
    return out


def adaptation_summary(states):
    """What the online adaptation did in one session, from its controller/state messages ((time, msg) list):
    the Middle offset at the end and its largest magnitude [deg], and the share of periods it learnt in."""
    on = [m for _, m in states if m.adaptation]
    if not on:
        return None
    return {"final_offset": on[-1].middle_offset_deg, "max_offset": max(abs(m.middle_offset_deg) for m in on),
            "learning": sum(1 for m in on if m.adapting) / len(on)}


class Breakdown:
    """Trials broken down by user and controller, as the reports tabulate them: Table III's entries, the motion,
    the safety rules in force, and each user's first repetition of each task (for the figures)."""

    def __init__(self):
        self.t3 = {}  # {user: {(direction, controller): table3_entry}}
        self.motion = {}  # {(user, task): {controller: motion_metrics entry}}
        self.first = {}  # {task: {user: {controller: trial}}}
        self.safety = {}  # {(user, controller): safety_fractions}

    def add(self, user, ctrl, trials, safety_msgs=None):
        """trials: {(task, repetition): trial} of one user and controller (none: its Table III cells are n/a);
        safety_msgs: their safety/state messages ((time, msg), in time order), None to leave the controller out
        of the safety table."""
        for d in "LSR":
            self.t3.setdefault(user, {})[(d, ctrl)] = table3_entry(trials, d)
        for task, m in motion_metrics(trials).items():
            self.motion.setdefault((user, task), {})[ctrl] = m
        for (task, _), trial in sorted(trials.items(), reverse=True):  # the lowest repetition comes last: the first
            self.first.setdefault(task, {}).setdefault(user, {})[ctrl] = trial
        if safety_msgs is not None:
            self.safety[(user, ctrl)] = safety_fractions(safety_msgs)


# ------------------------------------------------------------------ several seeds

def aggregate(summaries):
    """Per (user, controller), over the runs' summary.json dicts (one per seed): lists of the per-seed figures."""
    out = {}
    for s in summaries:
        ctrls = s["controllers"]
        per_trial = len(s["tasks"]) * s["repetitions"]
        for u in s["users"]:
            t3 = s["table3"].get(str(u), s["table3"].get(u, {}))
            for c in ctrls:
                a = out.setdefault((u, c), {"reduction": {d: [] for d in "LSR"}, "err": [], "err_max": [], "time": [],
                                            "yaw_sd_S": [], "yaw_sd": [], "completed": 0, "trials": 0, "ok": [],
                                            "rules": {}, "targets_missed": [], "targets": {}})
                if c != "CC":
                    for d in "LSR":
                        cc, pc = t3.get("%s-CC" % d), t3.get("%s-%s" % (d, c))
                        a["reduction"][d].append(reduction(cc, pc) if cc and pc else float("nan"))
                cells = [s["motion"][k][c] for k in s["motion"] if k.split("-", 1)[0] == str(u) and c in s["motion"][k]]
                a["err"].append(np.mean([m["err"] for m in cells]) if cells else float("nan"))
                a["err_max"].append(max(m["err_max"] for m in cells) if cells else float("nan"))
                a["time"].append(np.nanmean([m["time"] for m in cells]) if cells else float("nan"))
                a["yaw_sd"].append(np.nanmean([m["yaw_sd"] for m in cells]) if cells else float("nan"))
                s_cell = s["motion"].get("%s-S" % u, {}).get(c)
                a["yaw_sd_S"].append(s_cell["yaw_sd"] if s_cell else float("nan"))
                a["trials"] += per_trial
                a["completed"] += per_trial - s.get("not_completed_by", {}).get("%s-%s" % (u, c), 0)
                sf = s["safety"].get("%s-%s" % (u, c), {})
                a["ok"].append(100.0 * sf.get("ok", float("nan")))
                for rule, f in sf.items():
                    a["rules"].setdefault(rule, []).append(100.0 * f)
                for row in s.get("targets", {}).get(c, []):
                    if row["user"] != u:
                        continue
                    a["targets"].setdefault(row["target"], []).append(bool(row["met"]))
                    if not row["met"]:
                        a["targets_missed"].append("seed %s: %s (%s)" % (s.get("seed"), row["target"], row["figure"]))
    return out
