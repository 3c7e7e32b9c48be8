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


def format_table3(t3):
    rows = ["**Table III.** Wrist torque [N m] of the right hand, μ ± σ, conventional (CC) vs proposed (PC) "
            "controller; |τ| is the mean magnitude and the reduction is 1 − |τ|PC / |τ|CC.", "",
            "| User | L-CC | L-PC | S-CC | S-PC | R-CC | R-PC | reduction L / S / R |",
            "|---|---|---|---|---|---|---|---|"]
    for user, e in t3.items():
        cells, red = [], []
        for dname in "LSR":
            cc, pc = e[(dname, "CC")], e[(dname, "PC")]
            cells += [_ms((cc["mean"], cc["sd"])), _ms((pc["mean"], pc["sd"]))]
            red.append("%.1f %%" % (100.0 * (1.0 - pc["abs"] / cc["abs"])) if cc["abs"] > 0 and np.isfinite(pc["abs"]) else "n/a")
        rows.append("| %s | %s | %s |" % (user, " | ".join(cells), " / ".join(red)))
    return "\n".join(rows) + "\n"


def format_motion(metrics):
    rows = ["**Motion.** Per task, mean over repetitions: completion time [s], mean and max |path error| [m], "
            "sd of the commanded yaw rate (cmd/safe) [deg/s].", "",
            "| User | Task | CC time | PC time | CC path error mean / max | PC path error mean / max | "
            "CC yaw-rate sd | PC yaw-rate sd |", "|---|---|---|---|---|---|---|---|"]
    for (user, task), m in metrics.items():
        def g(c, k, fmt="%.2f"):
            v = m.get(c, {}).get(k, float("nan"))
            return fmt % v if np.isfinite(v) else "n/a"
        rows.append("| %s | %s | %s | %s | %s / %s | %s / %s | %s | %s |" % (
            user, task, g("CC", "time", "%.1f"), g("PC", "time", "%.1f"), g("CC", "err"), g("CC", "err_max"),
            g("PC", "err"), g("PC", "err_max"), g("CC", "yaw_sd", "%.1f"), g("PC", "yaw_sd", "%.1f")))
    return "\n".join(rows) + "\n"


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
            user, "1 (CC)" if ctrl == "CC" else "2 (PC)", ", ".join("%s %.1f %%" % (k, 100 * v) for k, v in f.items()),
            "none" if not s else "; ".join("%s rep %d at %.1f s: %s" % x for x in s)))
    return "\n".join(rows) + "\n"


# ------------------------------------------------------------------ figures

def plot_task(out_dir, task, per_user, what):
    """per_user: {user: {'CC': trial, 'PC': trial}} (first repetition). what: heading | torque | path."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    users = sorted(per_user)
    fig, axes = plt.subplots(1, len(users), figsize=(3.2 * len(users), 3.0), squeeze=False)
    for ax, u in zip(axes[0], users):
        for c, style in (("CC", "tab:red"), ("PC", "tab:blue")):
            d = per_user[u].get(c)
            if d is None:
                continue
            label = "conventional (CC)" if c == "CC" else "proposed fuzzy (PC)"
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
        ax.set_title("user %s" % u)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("%s, task %s (simulated)" % ({"heading": "Walker heading", "torque": "Wrist torque",
                                               "path": "Path"}[what], task), fontsize=10)
    fig.tight_layout()
    name = "%s_%s.png" % (what, task)
    fig.savefig(os.path.join(out_dir, name), dpi=90)
    plt.close(fig)
    return name
