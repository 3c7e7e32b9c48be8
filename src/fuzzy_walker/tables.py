"""The Markdown tables of the reports: Tables I-III as in the paper, the motion, the safety rules, the terms of
each calibration, the adaptation, the improved controller's targets, and the tables over several seeds.
Each takes the figures metrics and analysis compute and returns the table's text (a caption, then the rows).
"""
import numpy as np

from fuzzy_walker import analysis, calibration
from fuzzy_walker.controllers import ORDER
from fuzzy_walker.metrics import reduction


def markdown_table(caption, columns, rows):
    """A caption, a blank line and a Markdown table: a header of `columns`, a row per list of cells. A row with
    fewer cells than columns leaves the rest empty (its last cell runs on, as a refusal's reason does)."""
    lines = [caption, "", "| %s |" % " | ".join(columns), "|" + "---|" * len(columns)]
    lines += ["| %s |" % " | ".join(str(c) for c in r) + "|" * (len(columns) - len(r)) for r in rows]
    return "\n".join(lines) + "\n"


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


def _pct(v):
    return "%.1f %%" % v if np.isfinite(v) else "n/a"


def _num(v, fmt="%.2f"):
    return fmt % v if np.isfinite(v) else "n/a"


def format_table1(results):
    """results: {user: analysis.analyse result}."""
    return markdown_table(
        "**Table I.** Shoulder abduction [deg] per direction of movement (μ ± σ of the window-60 moving "
        "average) and paired t-tests.", ["User", "L", "S", "R", "L vs. S", "S vs. R"],
        [[user] + [_ms(r["table1"][d]["angle"]) for d in "LSR"] + [_t(r["table1"]["t_LS"]), _t(r["table1"]["t_SR"])]
         for user, r in results.items()])


def format_table2(results):
    """results: {user: analysis.analyse result}."""
    return markdown_table(
        "**Table II.** Mean Pearson correlation of abduction angle and handle torque per task "
        "(SL: straight then left turn, SR: straight then right turn; trials averaged).", ["User", "SL", "SR", "trials"],
        [[user, _num(t2["SL"]["mean"]), _num(t2["SR"]["mean"]),
          "%d SL, %d SR, %d S" % (t2["SL"]["trials"], t2["SR"]["trials"], t2["S"]["trials"])]
         for user, t2 in ((u, r["table2"]) for u, r in results.items())])


def format_table3(t3, ctrls=("CC", "PC"), hand="right"):
    """t3: {user: {(direction, controller): table3_entry}}; ctrls: CC first, then the fuzzy variants; hand: the
    working one."""
    pcs = ctrls[1:]
    return markdown_table(
        "**Table III.** Wrist torque [N m] of the %s hand, μ ± σ, conventional (CC) vs %s; |τ| is the "
        "mean magnitude and the reduction is 1 − |τ|PC / |τ|CC, per direction L / S / R." % (hand, ", ".join(pcs)),
        ["User"] + ["%s-%s" % (d, c) for d in "LSR" for c in ctrls] + ["reduction %s" % c for c in pcs],
        [[user] + [_ms((e[(d, c)]["mean"], e[(d, c)]["sd"])) for d in "LSR" for c in ctrls]
         + [" / ".join(_pct(reduction(e[(d, "CC")], e[(d, c)])) for d in "LSR") for c in pcs]
         for user, e in t3.items()])


def format_motion(metrics, ctrls=("CC", "PC")):
    """metrics: {(user, task): {controller: metrics.motion_metrics entry}}."""
    def g(m, c, k, fmt="%.2f"):
        return _num(m.get(c, {}).get(k, float("nan")), fmt)
    return markdown_table(
        "**Motion.** Per task, mean over repetitions: completion time [s], mean / max |path error| [m], "
        "sd of the commanded yaw rate (cmd/safe) [deg/s].",
        ["User", "Task"] + ["%s time" % c for c in ctrls] + ["%s path error" % c for c in ctrls]
        + ["%s yaw-rate sd" % c for c in ctrls],
        [[user, task] + [g(m, c, "time", "%.1f") for c in ctrls]
         + ["%s / %s" % (g(m, c, "err"), g(m, c, "err_max")) for c in ctrls] + [g(m, c, "yaw_sd", "%.1f") for c in ctrls]
         for (user, task), m in metrics.items()])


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
            r = reduction(t3[u][(d, "CC")], t3[u][(d, ctrl)]) if (d, ctrl) in t3.get(u, {}) else float("nan")
            ok = np.isfinite(r) and (r >= need if need > 0 else r > 0)
            out.append(("%s |wrist torque| reduced %s" % (d, ">= %.0f %%" % need if need > 0 else "> 0"), u, bool(ok),
                        _pct(r)))
        m = motion.get((u, "S"), {})
        a, b = m.get(ctrl, {}).get("yaw_sd", float("nan")), m.get("CC", {}).get("yaw_sd", float("nan"))
        out.append(("S yaw-rate sd below CC's", u, bool(np.isfinite(a) and np.isfinite(b) and a < b),
                    "%.1f vs CC %.1f deg/s" % (a, b)))
    return out


def format_targets(rows, ctrl):
    """rows: targets()."""
    return markdown_table("**Targets** of %s against CC, per virtual user." % ctrl, ["Target", "User", "met", "figure"],
                          [[target, u, "yes" if met else "**no**", fig] for target, u, met, fig in rows])


def format_safety(fractions, stops=None):
    """fractions: {(user, controller): metrics.safety_fractions}; stops: {(user, controller): metrics.false_stops}."""
    stops = stops or {}
    return markdown_table(
        "**Safety.** Share of each session (standing between trials included) that each safety rule was "
        "in force (anything but ok stops or slows the walker), and the stops while a user was walking "
        "(from 2 s into a trial to the finish line), where only a fault should stop it.",
        ["User", "Experiment", "rules", "stops while walking"],
        [[user, "1 (CC)" if ctrl == "CC" else "2 (%s)" % ctrl, ", ".join("%s %.1f %%" % (k, 100 * v) for k, v in f.items()),
          "; ".join("%s rep %d at %.1f s: %s" % x for x in stops.get((user, ctrl), [])) or "none"]
         for (user, ctrl), f in fractions.items()])


# ------------------------------------------------------------------ calibrations side by side

CALIBRATIONS = (("paper", "sensor"), ("spread", "grip"))  # the paper's, the improved one


def format_terms(results, calibrations=CALIBRATIONS):
    """The terms each calibration gives from Experiment-1 analyses ({user: result}), as centre / width, and how
    often that session's straight walking would have fired Low or High more strongly than Middle under them."""
    rows, notes = [], []
    for user, result in results.items():
        for rule, source in calibrations:
            try:
                p = calibration.profile_from(result, rule, source)
            except analysis.AnalysisError as e:
                rows.append([user, rule, source, "refused: %s" % e])
                continue
            notes += ["- user %s, %s widths on the %s torque: %s." % (user, rule, source, n) for n in p.get("notes", [])]
            lo, hi = calibration.straight_misfires(result, p)
            rows.append([user, rule, source] + ["%.2f / %.2f" % (p[k + "_center"], p[k + "_width"]) for k in (
                "angle_low", "angle_middle", "angle_high", "torque_negative", "torque_neutral", "torque_positive")]
                + ["%s / %s" % (_pct(100 * lo), _pct(100 * hi))])
    return markdown_table(
        "**Terms.** Centre / width of each calibration's terms (angles [deg], torques [N m]) and how often "
        "Experiment-1 straight walking would have had Low or High stronger than Middle under them.",
        ["User", "widths", "torque", "Low", "Middle", "High", "Negative", "Neutral", "Positive",
         "straight as Low / High"], rows) + ("\n".join(notes) + "\n\n" if notes else "")


def format_adaptation(rows):
    """rows: {(user, controller): metrics.adaptation_summary()} for the controllers with the adaptation on."""
    if not rows:
        return ""
    return markdown_table(
        "**Adaptation.** Where the online adaptation moved the abduction terms in each session [deg], and "
        "the share of control periods it learnt in (confident straight walking).",
        ["User", "Controller", "offset at the end", "largest offset", "learning"],
        [[u, c, "%+.2f" % a["final_offset"], "%.2f" % a["max_offset"], "%.0f %%" % (100 * a["learning"])]
         for (u, c), a in sorted(rows.items())])


# ------------------------------------------------------------------ several seeds

def _msd(values, fmt="%.2f"):
    v = np.array([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return "n/a"
    return (fmt + " ± " + fmt) % (v.mean(), v.std(ddof=1) if len(v) > 1 else 0.0)


def _in_order(ctrl):
    return ORDER.index(ctrl) if ctrl in ORDER else len(ORDER)


def format_verdicts(agg, ctrl):
    """The targets of `ctrl` against CC per user, as how many of the seeds met each (metrics.aggregate())."""
    users = sorted(u for (u, c), a in agg.items() if c == ctrl and a["targets"])
    names = []
    for u in users:
        names += [t for t in agg[(u, ctrl)]["targets"] if t not in names]

    def cell(v):
        return "%d/%d%s" % (sum(v), len(v), "" if v and all(v) else " **missed**")
    return markdown_table("\n**Targets of %s** against CC: the seeds that met each, per virtual user." % ctrl,
                          ["Target"] + ["user %s" % u for u in users],
                          [[t.replace("|", "\\|")]  # |tau| must not split a cell
                           + [cell(agg[(u, ctrl)]["targets"].get(t, [])) for u in users] for t in names])


def format_seeds(agg, seeds):
    """agg: metrics.aggregate() over the seeds' summaries."""
    rows = []
    for (u, c), a in sorted(agg.items(), key=lambda kv: (kv[0][0], _in_order(kv[0][1]))):
        others = ", ".join("%s %s" % (r, _msd(v, "%.1f")) for r, v in sorted(a["rules"].items()) if r != "ok")
        rows.append([u, c] + ["—" if c == "CC" else _msd(a["reduction"][d], "%.1f") for d in "LSR"]
                    + [_msd(a["err"]), _msd(a["err_max"]), "%s/%s" % (a["completed"], a["trials"]), _msd(a["time"], "%.1f"),
                       _msd(a["yaw_sd_S"], "%.1f"), _msd(a["yaw_sd"], "%.1f"),
                       "ok %s%s" % (_msd(a["ok"], "%.1f"), "; " + others if others else "")])
    table = markdown_table(
        "**Over seeds %s** (mean ± sd over seeds): |wrist torque| reduction against CC per direction [%%], "
        "mean and max |path error| [m], trials completed, completion time [s], commanded yaw-rate sd on S and "
        "over all tasks [deg/s], and the share of time the safety supervisor said ok [%%] (the other rules "
        "beside it)." % ", ".join(map(str, seeds)),
        ["User", "Controller", "reduction L", "reduction S", "reduction R", "path error mean", "path error max",
         "completed", "time", "yaw-rate sd S", "yaw-rate sd", "safety"], rows)
    lines = [format_verdicts(agg, c) for c in sorted({c for (_, c), a in agg.items() if a["targets"]}, key=_in_order)]
    missed = [(u, c, m) for (u, c), a in sorted(agg.items(), key=lambda kv: str(kv[0])) for m in a["targets_missed"]]
    lines += ["", "Targets missed: " + ("none." if not missed else "")]
    lines += ["- user %s, %s, %s" % x for x in missed]
    return table + "\n".join(lines) + "\n"
