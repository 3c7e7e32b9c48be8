"""The cohort report over several participants' session folders (`session --cohort DIR... --out DIR`), and the
CSV export of every kept trial's time series for labs that analyse in R or MATLAB.

cohort.md holds, per participant, Tables I-III, the motion and the comfort ratings; across participants, each
figure's mean ± sd, and per direction of movement a Wilcoxon signed-rank test (scipy.stats.wilcoxon) of the
participants' mean |wrist torque| with PC against CC, and of each task's completion time. A participant is
one unit: every folder must be a different participant (a repeated session is not an independent one).
csv/<participant>/<trial>_a<attempt>/<topic>.csv: one file per recorded topic, a row per message: `time` (the
message's header stamp, or its arrival when it has none) [s] and every numeric, boolean or text field, flattened.
"""
import csv
import json
import math
import os

import numpy as np
from scipy import stats

from fuzzy_walker import metrics, report, tables
from fuzzy_walker.manifest import CONTROLLERS
from fuzzy_walker.protocol_report import rating_text
from fuzzy_walker.runfolder import write_atomic

TASK_OF = {"L": "SL", "S": "S", "R": "SR"}


class CohortError(Exception):
    """The folders do not make a cohort; the message says why."""


def wilcoxon(pc, cc):
    """Two-sided Wilcoxon signed-rank test of paired values (participants); None with fewer than two pairs or
    no difference at all."""
    pairs = [(a, b) for a, b in zip(pc, cc) if math.isfinite(a) and math.isfinite(b)]
    if len(pairs) < 2 or all(a == b for a, b in pairs):
        return None
    r = stats.wilcoxon([a for a, _ in pairs], [b for _, b in pairs])
    return {"n": len(pairs), "W": float(r.statistic), "p": float(r.pvalue)}


def mean_sd(values):
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if len(v) == 0:
        return "n/a"
    return "%.2f ± %.2f (n %d)" % (v.mean(), v.std(ddof=1) if len(v) > 1 else 0.0, len(v))


def _w(t):
    return "n/a (fewer than two participants with both)" if t is None else "W = %.1f, p = %.3f (n %d)" % (
        t["W"], t["p"], t["n"])


def across(breakdown, pids):
    """Per direction (Table III) and task (motion): each participant's CC and PC figure, mean ± sd across them,
    and the Wilcoxon test of PC against CC."""
    rows, out = [], {}
    for d in "LSR":
        cc = [breakdown.t3[p][(d, "CC")]["abs"] for p in pids]
        pc = [breakdown.t3[p][(d, "PC")]["abs"] for p in pids]
        red = [metrics.reduction(breakdown.t3[p][(d, "CC")], breakdown.t3[p][(d, "PC")]) for p in pids]
        t = wilcoxon(pc, cc)
        out["abs_" + d] = {"CC": cc, "PC": pc, "wilcoxon": t}
        rows.append(["|τ| %s (%s) [N m]" % (d, TASK_OF[d]), mean_sd(cc), mean_sd(pc), mean_sd(red), _w(t)])
    for task in ("S", "SL", "SR"):
        cc = [breakdown.motion.get((p, task), {}).get("CC", {}).get("time", math.nan) for p in pids]
        pc = [breakdown.motion.get((p, task), {}).get("PC", {}).get("time", math.nan) for p in pids]
        t = wilcoxon(pc, cc)
        out["time_" + task] = {"CC": cc, "PC": pc, "wilcoxon": t}
        rows.append(["completion time %s [s]" % task, mean_sd(cc), mean_sd(pc), "-", _w(t)])
    return rows, out


def flatten(msg, prefix=""):
    """A message's numeric, boolean and text fields, nested ones joined by '.', arrays by index."""
    out = {}
    for name in getattr(msg, "__slots__", []):
        v = getattr(msg, name)
        key = prefix + name
        if hasattr(v, "__slots__"):
            if hasattr(v, "to_sec"):
                out[key] = v.to_sec()
            else:
                out.update(flatten(v, key + "."))
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                out.update(flatten(x, "%s.%d." % (key, i)) if hasattr(x, "__slots__") else {"%s.%d" % (key, i): x})
        elif isinstance(v, (int, float, bool, str)):
            out[key] = v
    return out


def export_csv(folder, out):
    """Every kept trial's bag of the session in `folder` as CSV files under out/csv/<participant>/. Returns how
    many files."""
    import rosbag
    from fuzzy_walker.manifest import Manifest
    m = Manifest.load(folder)
    n = 0
    for a in m.kept():
        dest = os.path.join(out, "csv", m.data["participant"], "%s_a%d" % (a["id"], a["attempt"]))
        os.makedirs(dest, exist_ok=True)
        by_topic = {}
        with rosbag.Bag(os.path.join(folder, a["bag"])) as bag:
            for topic, msg, t in bag.read_messages():
                header = getattr(msg, "header", None)
                row = {"time": header.stamp.to_sec() if header is not None else t.to_sec()}
                row.update(flatten(msg))
                by_topic.setdefault(topic, []).append(row)
        for topic, rows in by_topic.items():
            cols = ["time"] + sorted({k for r in rows for k in r if k != "time"})
            with open(os.path.join(dest, topic.strip("/").replace("/", "_") + ".csv"), "w", newline="") as f:
                w = csv.DictWriter(f, cols)
                w.writeheader()
                w.writerows(rows)
            n += 1
    return n


def order_text(sessions):
    """What the cohort's orders of the controllers say about an order effect."""
    orders = [s["manifest"].data.get("order", "paper") for s in sessions]
    if all(o == "paper" for o in orders):
        return "The order was fixed in every session (CC before PC): the differences include any order effect."
    counts = ", ".join("%s %d" % (o, orders.count(o)) for o in ("paper", "cc-pc", "pc-cc") if o in orders)
    balanced = "paper" not in orders and orders.count("cc-pc") == orders.count("pc-cc")
    verdict = "Counterbalanced: as many CC-first as PC-first participants." if balanced else \
        "Not counterbalanced: the differences may include an order effect."
    return "Orders: %s. %s" % (counts, verdict)


def write_cohort_report(folders, out):
    """cohort.md, cohort.json and the CSV export in `out` over the session folders; returns the report's text.
    CohortError when a folder repeats a participant or none has both experiments."""
    sessions = [report.session_data(f) for f in folders]
    pids = [s["manifest"].data["participant"] for s in sessions]
    if len(set(pids)) < len(pids):
        raise CohortError("a participant appears twice (%s): one session per participant" % ", ".join(
            sorted({p for p in pids if pids.count(p) > 1})))
    os.makedirs(out, exist_ok=True)
    breakdown = metrics.Breakdown()
    results = {}
    for s, pid in zip(sessions, pids):
        report.add_session(breakdown, s)
        if s["result"] is not None:
            results[pid] = s["result"]
    rows, figures = across(breakdown, pids)
    sides = sorted({s["manifest"].data["side"] for s in sessions})
    lines = ["# Cohort of %d participants" % len(pids), "",
             "Sessions: %s." % ", ".join("%s (%s)" % (p, os.path.basename(f)) for p, f in zip(pids, folders)), "",
             "## Per participant", ""]
    if results:
        lines += [tables.format_table1(results), tables.format_table2(results)]
    lines += [tables.format_table3(breakdown.t3, list(CONTROLLERS), "/".join(sides) + " (working)"),
              tables.format_motion(breakdown.motion, list(CONTROLLERS)),
              tables.markdown_table("**Comfort** (Likert 1-5, or unable / declined).", ["Participant"] +
                                    [CONTROLLERS[c] for c in CONTROLLERS],
                                    [[p] + [rating_text(s["manifest"].data["likert"].get(c)) for c in CONTROLLERS]
                                     for p, s in zip(pids, sessions)]),
              "## Across participants", "",
              tables.markdown_table("**PC against CC across participants**: mean ± sd of the participants' figures "
                                    "and the Wilcoxon signed-rank test (two-sided, scipy.stats.wilcoxon) of each "
                                    "participant's PC figure against their CC one.",
                                    ["figure", "CC", "PC", "reduction [%]", "Wilcoxon PC vs. CC"], rows)]
    ratings = {c: [s["manifest"].data["likert"].get(c) for s in sessions] for c in CONTROLLERS}
    lines += ["Comfort: " + "; ".join("%s %s, %d unable or declined" % (
        CONTROLLERS[c], mean_sd([v for v in vs if isinstance(v, int)]), sum(isinstance(v, dict) for v in vs))
        for c, vs in ratings.items()) + ".", ""]
    events = sum(len(s["manifest"].data.get("events", [])) for s in sessions)
    lines += ["Adverse events: %d in all (each session's report lists them)." % events, "", order_text(sessions), ""]
    n_csv = sum(export_csv(f, out) for f in folders)
    lines += ["Time series: %d CSV files under `csv/` (one per recorded topic of each kept trial)." % n_csv, ""]
    text = "\n".join(lines) + "\n"
    write_atomic(os.path.join(out, "cohort.md"), text)
    write_atomic(os.path.join(out, "cohort.json"), json.dumps({"participants": pids, "figures": figures},
                                                              indent=1, default=float))
    return text
