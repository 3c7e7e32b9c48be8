"""What a session's report adds for a reviewer, beside the tables the simulated trials share (report.py): Table I's
tests over trials rather than samples, the readiness checklists, the adverse events, the rests, the software and
launch that ran, and the protocol's limitations.

Table I's paired t-tests (tables.format_table1) pair 50 Hz samples, which are not independent; they stay, labelled
as sample-level. The test to cite is over trials: each turning trial gives one pair, the mean abduction while
turning and while walking straight before it in the same trial, and the pairs go into a paired t-test and a
Wilcoxon signed-rank test (scipy.stats) with n the number of trials.
"""
import math

import numpy as np
from scipy import stats

from fuzzy_walker import analysis, tables

SAMPLE_LEVEL = ("Table I's t-tests are **sample-level** (50 Hz samples of the moving average, not independent; "
                "their df counts samples): descriptive only. The per-trial table below is the test.")
TASK_OF_TURN = {"L": "SL", "R": "SR"}


def per_trial_table1(series_list, side):
    """Each Experiment-1 trial's series analysed alone: its mean abduction [deg] per direction. Returns
    {"trials": [{"type", "L", "S", "R"}], "tests": {"L": ..., "R": ...}} with each turn's paired tests over the
    trials that turned that way (None where fewer than two)."""
    rows = []
    for series in series_list:
        try:
            r = analysis.analyse(series, side=side)
        except analysis.AnalysisError:
            continue  # too short alone; it still counts in the pooled Table I
        kind = r["trials"][0]["type"] if r["trials"] else "S"
        rows.append(dict({d: r["table1"][d]["angle"][0] if r["table1"][d]["n"] else math.nan for d in "LSR"},
                         type=kind))
    tests = {}
    for turn in "LR":
        pairs = [(t[turn], t["S"]) for t in rows if t["type"] == TASK_OF_TURN[turn]
                 and math.isfinite(t[turn]) and math.isfinite(t["S"])]
        tests[turn] = paired_tests(np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))
    return {"trials": rows, "tests": tests}


def paired_tests(a, b):
    """Paired t-test and Wilcoxon signed-rank test of a against b (scipy.stats); None with fewer than two
    pairs. The mean difference and its sd, n, t, df and both p."""
    n = len(a)
    if n < 2:
        return {"n": n} if n else None
    diff = a - b
    out = {"n": n, "diff_mean": float(np.mean(diff)), "diff_sd": float(np.std(diff, ddof=1))}
    if np.all(diff == diff[0]):
        out.update(t=math.nan, p_t=math.nan, p_w=math.nan)
        return out
    t = stats.ttest_rel(a, b)
    w = stats.wilcoxon(a, b)
    out.update(t=float(t.statistic), df=n - 1, p_t=float(t.pvalue), p_w=float(w.pvalue))
    return out


def _p(v):
    return "n/a" if v is None or not math.isfinite(v) else "%.3f" % v


def format_test(e):
    if not e:
        return "n/a (no trial)"
    if "t" not in e:
        return "n/a (%d trial: a test needs two)" % e["n"]
    return "Δ %.1f ± %.1f deg, t = %.2f (df %d), p = %s; Wilcoxon p = %s (n %d trials)" % (
        e["diff_mean"], e["diff_sd"], e["t"], e["df"], _p(e["p_t"]), _p(e["p_w"]), e["n"])


def format_per_trial(pt):
    rows = [["turning left (SL trials): L vs. S", format_test(pt["tests"]["L"])],
            ["turning right (SR trials): R vs. S", format_test(pt["tests"]["R"])]]
    return tables.markdown_table(
        "**Table I, per trial.** Mean shoulder abduction while turning against the straight walking of the same "
        "trial, one pair per trial (%d Experiment-1 trials analysed alone)." % len(pt["trials"]),
        ["comparison", "over trials"], rows)


def rating_text(v):
    """A Likert entry as the report shows it: the number, or unable / declined with the reason."""
    if v is None:
        return "not asked"
    if isinstance(v, dict):
        return "%s (%s)" % (v["status"], v["reason"])
    return str(v)


def sections(d):
    """The report's sections from the manifest `d`: readiness, adverse events, rests, software, limitations."""
    out = []
    if d.get("checklists"):
        out.append(tables.markdown_table(
            "## Readiness", ["time", "consent", "spotter", "gait belt", "e-stop tried", "limits in force"],
            [[c["time"]] + ["yes" if c[k] else "NO" for k in ("consent", "spotter", "gait_belt", "estop_tried")]
             + [", ".join("%s %g" % kv for kv in sorted(c["limits"].items())) or "-"] for c in d["checklists"]]))
    events = d.get("events", [])
    out.append(tables.markdown_table(
        "## Adverse events (%d)" % len(events), ["time", "trial", "type", "severity", "action taken", "from"],
        [[e["time"], "%s a%s" % (e["trial"], e["attempt"]) if e["trial"] else "between trials", e["type"],
          e["severity"], e["action"] or "-", e["source"]] for e in events] or [["-", "-", "none", "-", "-", "-"]]))
    rests = d.get("rests", [])
    out.append(tables.markdown_table(
        "## Rests (%d)" % len(rests), ["time", "when", "length [s]", "fatigue (Borg CR10)"],
        [[r["time"], r["why"], "%.0f" % r["seconds"], "-" if r["borg"] is None else "%g" % r["borg"]]
         for r in rests] or [["-", "none", "-", "-"]]))
    for g in d.get("graphs", []):
        launch = g["launch"] if isinstance(g["launch"], str) else "roslaunch " + " ".join(g["launch"])
        wf = g["walker_file"]
        wf = wf if isinstance(wf, str) or wf is None else "%s (sha256 %s, copied to %s)" % (
            wf["path"], wf["sha256"][:12], wf["copy"])
        out += ["**Software** %s at %s; the graph: `%s`; walker file: %s." % (g["version"], g["time"], launch, wf), ""]
    order = d.get("order", "paper")
    if order == "paper":
        limit = ("- The order is fixed: Experiment 1 (CC) always before Experiment 2 (PC), since the fuzzy profile is "
                 "calibrated from Experiment 1. Differences between the controllers therefore include any order "
                 "effect (practice, fatigue, familiarity with the walker); the rests and fatigue ratings above bear "
                 "on it. `session --order cc-pc|pc-cc` counterbalances it.")
    else:
        first, second = order.upper().split("-")
        limit = ("- Order %s: Experiment 1 (CC) calibrated the profile and is not compared; Experiment 2 compared a "
                 "%s block, then a %s block. One participant's comparison still carries that order's effect "
                 "(practice, fatigue); across participants it cancels only when the cohort alternates cc-pc and "
                 "pc-cc. The calibration block's practice reaches both blocks." % (order, first, second))
    out += ["## Limitations", "", limit,
            "- Per-trial tests rest on few trials per participant; the cohort report (session --cohort) tests "
            "across participants.", ""]
    return out
