"""Tables (Markdown) and figures (PNG) of the simulated experiments."""
import math
import os

import numpy as np

from .sim import model

DIRECTIONS = {"L": "SL", "S": "S", "R": "SR"}  # direction of movement -> the task it is measured in


def _ms(m_sd, fmt="%.2f"):
    m, s = m_sd
    if not (np.isfinite(m) and np.isfinite(s)):
        return "n/a"
    return (fmt + " ± " + fmt) % (m, s)


def _t(entry):
    if not entry:
        return "n/a"
    p = entry["p"]
    ps = "p < 0.05" if p < 0.05 else "p = %.2f" % p
    return "%s, t = %.2f (df %d)" % (ps, entry["t"], entry["df"])


def format_table1(results):
    rows = ["**Table I.** Shoulder abduction [deg] per direction of movement (μ ± σ of the window-60 moving "
            "average) and paired t-tests.", "",
            "| User | L | S | R | L vs. S | S vs. R |", "|---|---|---|---|---|---|"]
    for user, r in results.items():
        t1 = r["table1"]
        rows.append("| %s | %s | %s | %s | %s | %s |" % (user, _ms(t1["L"]["angle"]), _ms(t1["S"]["angle"]),
                                                       _ms(t1["R"]["angle"]), _t(t1["t_LS"]), _t(t1["t_SR"])))
    return "\n".join(rows) + "\n"


def format_table2(results):
    rows = ["**Table II.** Mean Pearson correlation of abduction angle and handle torque per task "
            "(SL: straight then left turn, SR: straight then right turn; trials averaged).", "",
            "| User | SL | SR | trials |", "|---|---|---|---|"]
    for user, r in results.items():
        t2 = r["table2"]
        f = lambda k: "%.2f" % t2[k]["mean"] if np.isfinite(t2[k]["mean"]) else "n/a"  # noqa: E731
        rows.append("| %s | %s | %s | %d SL, %d SR, %d S |" % (user, f("SL"), f("SR"), t2["SL"]["trials"],
                                                             t2["SR"]["trials"], t2["S"]["trials"]))
    return "\n".join(rows) + "\n"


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
    from . import analysis  # the same thresholds as the Experiment-1 analysis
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


def _reduction(cc, pc):
    return 100.0 * (1.0 - pc["abs"] / cc["abs"]) if cc["abs"] > 0 and np.isfinite(pc["abs"]) else float("nan")


def _pct(v):
    return "%.1f %%" % v if np.isfinite(v) else "n/a"


def format_table3(t3, ctrls=("CC", "PC"), hand="right"):
    """t3: {user: {(direction, controller): table3_entry}}; ctrls: CC first, then the fuzzy variants; hand: the
    working one."""
    pcs = ctrls[1:]
    head = ["%s-%s" % (d, c) for d in "LSR" for c in ctrls]
    rows = ["**Table III.** Wrist torque [N m] of the %s hand, μ ± σ, conventional (CC) vs %s; |τ| is the "
            "mean magnitude and the reduction is 1 − |τ|PC / |τ|CC, per direction L / S / R." % (hand, ", ".join(pcs)), "",
            "| User | %s | %s |" % (" | ".join(head), " | ".join("reduction %s" % c for c in pcs)),
            "|---|%s" % ("---|" * (len(head) + len(pcs)))]
    for user, e in t3.items():
        cells = [_ms((e[(d, c)]["mean"], e[(d, c)]["sd"])) for d in "LSR" for c in ctrls]
        red = [" / ".join(_pct(_reduction(e[(d, "CC")], e[(d, c)])) for d in "LSR") for c in pcs]
        rows.append("| %s | %s | %s |" % (user, " | ".join(cells), " | ".join(red)))
    return "\n".join(rows) + "\n"


def format_motion(metrics, ctrls=("CC", "PC")):
    rows = ["**Motion.** Per task, mean over repetitions: completion time [s], mean / max |path error| [m], "
            "sd of the commanded yaw rate (cmd/safe) [deg/s].", "",
            "| User | Task | %s | %s | %s |" % (" | ".join("%s time" % c for c in ctrls),
                                               " | ".join("%s path error" % c for c in ctrls),
                                               " | ".join("%s yaw-rate sd" % c for c in ctrls)),
            "|---|---|%s" % ("---|" * (3 * len(ctrls)))]
    for (user, task), m in metrics.items():
        def g(c, k, fmt="%.2f"):
            v = m.get(c, {}).get(k, float("nan"))
            return fmt % v if np.isfinite(v) else "n/a"
        rows.append("| %s | %s | %s | %s | %s |" % (
            user, task, " | ".join(g(c, "time", "%.1f") for c in ctrls),
            " | ".join("%s / %s" % (g(c, "err"), g(c, "err_max")) for c in ctrls),
            " | ".join(g(c, "yaw_sd", "%.1f") for c in ctrls)))
    return "\n".join(rows) + "\n"


# The targets for the improved controller against CC, per virtual user
PATH_MARGIN = 0.05  # [m]
S_R_REDUCTION = 80.0  # [%]


def targets(t3, motion, incomplete_by_user, users, ctrl):
    """[(target, user, met, figure)] of `ctrl` against CC: every trial completes; mean path error no worse than
    CC's + PATH_MARGIN in every task; |wrist torque| reduced by >= S_R_REDUCTION for S and R and > 0 for L;
    yaw-rate sd on S lower than CC's."""
    out = []
    for u in users:
        n = incomplete_by_user.get((u, ctrl), 0)
        out.append(("every trial completes", u, n == 0, "%d not completed" % n))
        worst = None
        for (uu, task), m in motion.items():
            if uu != u or ctrl not in m or "CC" not in m:
                continue
            excess = m[ctrl]["err"] - m["CC"]["err"]
            if worst is None or excess > worst[0]:
                worst = (excess, task, m[ctrl]["err"], m["CC"]["err"])
        out.append(("path error <= CC + %.2f m" % PATH_MARGIN, u, worst is not None and worst[0] <= PATH_MARGIN,
                    "n/a" if worst is None else "worst %s: %.2f vs CC %.2f m" % (worst[1], worst[2], worst[3])))
        for d, need in (("S", S_R_REDUCTION), ("R", S_R_REDUCTION), ("L", 0.0)):
            r = _reduction(t3[u][(d, "CC")], t3[u][(d, ctrl)]) if (d, ctrl) in t3.get(u, {}) else float("nan")
            ok = np.isfinite(r) and (r >= need if need > 0 else r > 0)
            out.append(("%s |wrist torque| reduced %s" % (d, ">= %.0f %%" % need if need > 0 else "> 0"), u, bool(ok),
                        _pct(r)))
        m = motion.get((u, "S"), {})
        a, b = m.get(ctrl, {}).get("yaw_sd", float("nan")), m.get("CC", {}).get("yaw_sd", float("nan"))
        out.append(("S yaw-rate sd below CC's", u, bool(np.isfinite(a) and np.isfinite(b) and a < b),
                    "%.1f vs CC %.1f deg/s" % (a, b)))
    return out


def format_targets(rows, ctrl):
    lines = ["**Targets** of %s against CC, per virtual user." % ctrl, "",
             "| Target | User | met | figure |", "|---|---|---|---|"]
    for target, u, met, fig in rows:
        lines.append("| %s | %s | %s | %s |" % (target, u, "yes" if met else "**no**", fig))
    return "\n".join(lines) + "\n"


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


def format_safety(fractions, stops=None):
    stops = stops or {}
    rows = ["**Safety.** Share of each session (standing between trials included) that each safety rule was "
            "in force (anything but ok stops or slows the walker), and the stops while a user was walking "
            "(from 2 s into a trial to the finish line), where only a fault should stop it.", "",
            "| User | Experiment | rules | stops while walking |", "|---|---|---|---|"]
    for (user, ctrl), f in fractions.items():
        s = stops.get((user, ctrl), [])
        rows.append("| %s | %s | %s | %s |" % (
            user, "1 (CC)" if ctrl == "CC" else "2 (%s)" % ctrl, ", ".join("%s %.1f %%" % (k, 100 * v) for k, v in f.items()),
            "none" if not s else "; ".join("%s rep %d at %.1f s: %s" % x for x in s)))
    return "\n".join(rows) + "\n"


# ------------------------------------------------------------------ figures

CTRL_ORDER = ["CC", "PC", "PC-paper", "PC-improved", "PC-grip", "PC-spread", "PC-adapt", "PC-all", "PC-improved-w15",
              "PC-improved-t3"]
COLOURS = {"CC": "tab:red", "PC": "tab:blue", "PC-paper": "tab:blue", "PC-improved": "tab:green",
           "PC-grip": "tab:orange", "PC-spread": "tab:purple", "PC-adapt": "tab:brown", "PC-all": "tab:cyan",
           "PC-improved-w15": "tab:olive", "PC-improved-t3": "tab:pink"}


def plot_task(out_dir, task, per_user, what, source="simulated", user_label="user"):
    """per_user: {user: {controller: trial}} (first repetition). what: heading | torque | path. source: what the
    figure shows, in its title (simulated, or the participant session's)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    users = sorted(per_user)
    fig, axes = plt.subplots(1, len(users), figsize=(3.2 * len(users), 3.0), squeeze=False)
    for ax, u in zip(axes[0], users):
        for c, d in sorted(per_user[u].items(), key=lambda kv: CTRL_ORDER.index(kv[0]) if kv[0] in CTRL_ORDER else 99):
            style = COLOURS.get(c, "tab:gray")
            label = {"CC": "conventional (CC)"}.get(c, c)
            if what == "heading":
                ax.plot(d["t"], np.degrees(np.unwrap(d["yaw"])), color=style, label=label)
                ax.set_ylabel("heading [deg]")
            elif what == "torque":
                ax.plot(d["t"], d["wrist"], color=style, label=label, lw=0.8)
                ax.set_ylabel("wrist torque [N m]")
            else:
                ax.plot(d["x"], d["y"], color=style, label=label)
                ax.set_aspect("equal", adjustable="datalim")
                ax.set_ylabel("y [m]")
        if what == "path":
            pts = model.Course(task).points
            ax.plot(pts[:, 0], pts[:, 1], "k--", lw=0.8, label="course")
            ax.set_xlabel("x [m]")
        else:
            ax.set_xlabel("time [s]")
        ax.set_title("%s %s" % (user_label, u))
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("%s, task %s (%s)" % ({"heading": "Walker heading", "torque": "Wrist torque",
                                         "path": "Path"}[what], task, source), fontsize=10)
    fig.tight_layout()
    name = "%s_%s.png" % (what, task)
    fig.savefig(os.path.join(out_dir, name), dpi=90)
    plt.close(fig)
    return name


# ------------------------------------------------------------------ calibrations side by side

CALIBRATIONS = (("paper", "sensor"), ("spread", "grip"))  # the paper's, the improved one


def format_terms(results, calibrations=CALIBRATIONS):
    """The terms each calibration gives from Experiment-1 analyses ({user: result}), as centre / width, and how
    often that session's straight walking would have fired Low or High more strongly than Middle under them."""
    from . import analysis
    rows = ["**Terms.** Centre / width of each calibration's terms (angles [deg], torques [N m]) and how often "
            "Experiment-1 straight walking would have had Low or High stronger than Middle under them.", "",
            "| User | widths | torque | Low | Middle | High | Negative | Neutral | Positive | straight as Low / High |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for user, result in results.items():
        for rule, source in calibrations:
            try:
                p = analysis.profile_from(result, rule, source)
            except analysis.AnalysisError as e:
                rows.append("| %s | %s | %s | refused: %s |||||||" % (user, rule, source, e))
                continue
            cw = lambda k: "%.2f / %.2f" % (p[k + "_center"], p[k + "_width"])  # noqa: E731
            lo, hi = analysis.straight_misfires(result, p)
            rows.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s |" % (
                user, rule, source, cw("angle_low"), cw("angle_middle"), cw("angle_high"), cw("torque_negative"),
                cw("torque_neutral"), cw("torque_positive"), _pct(100 * lo), _pct(100 * hi)))
    return "\n".join(rows) + "\n"


def adaptation_summary(states):
    """What the online adaptation did in one session, from its controller/state messages ((time, msg) list):
    the Middle offset at the end and its largest magnitude [deg], and the share of periods it learnt in."""
    on = [m for _, m in states if m.adaptation]
    if not on:
        return None
    return {"final_offset": on[-1].middle_offset_deg, "max_offset": max(abs(m.middle_offset_deg) for m in on),
            "learning": sum(1 for m in on if m.adapting) / len(on)}


def format_adaptation(rows):
    """rows: {(user, controller): adaptation_summary()} for the controllers with the adaptation on."""
    if not rows:
        return ""
    out = ["**Adaptation.** Where the online adaptation moved the abduction terms in each session [deg], and "
           "the share of control periods it learnt in (confident straight walking).", "",
           "| User | Controller | offset at the end | largest offset | learning |", "|---|---|---|---|---|"]
    for (u, c), a in sorted(rows.items()):
        out.append("| %s | %s | %+.2f | %.2f | %.0f %% |" % (u, c, a["final_offset"], a["max_offset"], 100 * a["learning"]))
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------ several seeds

def _msd(values, fmt="%.2f"):
    v = np.array([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return "n/a"
    return (fmt + " ± " + fmt) % (v.mean(), v.std(ddof=1) if len(v) > 1 else 0.0)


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
                        a["reduction"][d].append(_reduction(cc, pc) if cc and pc else float("nan"))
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


def format_verdicts(agg, ctrl):
    """The targets of `ctrl` against CC per user, as how many of the seeds met each (aggregate())."""
    users = sorted(u for (u, c), a in agg.items() if c == ctrl and a["targets"])
    names = []
    for u in users:
        names += [t for t in agg[(u, ctrl)]["targets"] if t not in names]
    rows = ["", "**Targets of %s** against CC: the seeds that met each, per virtual user." % ctrl, "",
            "| Target | " + " | ".join("user %s" % u for u in users) + " |", "|---|" + "---|" * len(users)]
    for t in names:
        cells = []
        for u in users:
            v = agg[(u, ctrl)]["targets"].get(t, [])
            cells.append("%d/%d%s" % (sum(v), len(v), "" if v and all(v) else " **missed**"))
        rows.append("| %s | %s |" % (t.replace("|", "\\|"), " | ".join(cells)))  # |tau| must not split a cell
    return "\n".join(rows) + "\n"


def format_seeds(agg, seeds):
    rows = ["**Over seeds %s** (mean ± sd over seeds): |wrist torque| reduction against CC per direction [%%], "
            "mean and max |path error| [m], trials completed, completion time [s], commanded yaw-rate sd on S and "
            "over all tasks [deg/s], and the share of time the safety supervisor said ok [%%] (the other rules "
            "beside it)." % ", ".join(map(str, seeds)), "",
            "| User | Controller | reduction L | reduction S | reduction R | path error mean | path error max | "
            "completed | time | yaw-rate sd S | yaw-rate sd | safety |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for (u, c), a in sorted(agg.items(), key=lambda kv: (kv[0][0], CTRL_ORDER.index(kv[0][1])
                                                        if kv[0][1] in CTRL_ORDER else 99)):
        red = ["—" if c == "CC" else _msd(a["reduction"][d], "%.1f") for d in "LSR"]
        others = ", ".join("%s %s" % (r, _msd(v, "%.1f")) for r, v in sorted(a["rules"].items()) if r != "ok")
        rows.append("| %s | %s | %s | %s | %s | %s/%s | %s | %s | %s | ok %s%s |" % (
            u, c, " | ".join(red), _msd(a["err"]), _msd(a["err_max"]), a["completed"], a["trials"],
            _msd(a["time"], "%.1f"), _msd(a["yaw_sd_S"], "%.1f"), _msd(a["yaw_sd"], "%.1f"), _msd(a["ok"], "%.1f"),
            "; " + others if others else ""))
    rows += [format_verdicts(agg, c) for c in sorted({c for (_, c), a in agg.items() if a["targets"]},
                                                     key=lambda c: CTRL_ORDER.index(c) if c in CTRL_ORDER else 99)]
    missed = [(u, c, m) for (u, c), a in sorted(agg.items(), key=lambda kv: str(kv[0])) for m in a["targets_missed"]]
    rows += ["", "Targets missed: " + ("none." if not missed else "")]
    rows += ["- user %s, %s, %s" % x for x in missed]
    return "\n".join(rows) + "\n"
