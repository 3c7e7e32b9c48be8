"""The one report builder, for the simulated trials and the participant sessions alike: report.md (Tables I-III,
the motion, the safety rules, the figures) and summary.json in the run's folder.

Both reports break their trials (metrics' trial dicts) down by user and controller (metrics.Breakdown) for
Table III, the motion and safety tables and the figures. A trial run's report adds the virtual users' targets,
the stops while walking and the adaptation; a session's adds the comfort ratings and every attempt. A session's
report is built from its folder alone (manifest, bags, profile), so `session --report` writes it again without
a graph; a trial run's from the Experiment-1 analyses it made and its bags.
"""
import json
import math
import os
import sys

import numpy as np

from fuzzy_walker import analysis, figures, metrics, tables, topics
from fuzzy_walker.controllers import VARIANTS, describe, fuzzy
from fuzzy_walker.manifest import CONTROLLERS, Manifest
from fuzzy_walker.runfolder import write_atomic


def by_key(d):
    """A dict keyed by tuples as JSON wants it: each key joined with '-' (user-controller, direction-controller)."""
    return {"%s-%s" % k: v for k, v in d.items()}


# ------------------------------------------------------------------ the simulated trials

def scenario_text(args):
    """The run's scenario additions to the virtual users (trial --grip-offset, --max-wrist), or the default."""
    parts = []
    if getattr(args, "grip_offset", 0.0):
        parts.append("every hand pushes %.3f m further out than the configured grip point" % args.grip_offset)
    if getattr(args, "max_wrist", None) is not None:
        parts.append("every wrist at most %.1f N m" % args.max_wrist)
    return "; ".join(parts) or "the default population (virtual_users.yaml as it is)"


def write_trial_report(out, args, exp1, bags, raw_by_bag, incomplete, incomplete_by=None):
    """report.md and summary.json of a trial run in `out`. args: the run's (users, tasks, reps, seed, speed,
    variants, posture_drift); exp1: {user: Experiment-1 analysis}; bags: {controller: {user: bag path}};
    raw_by_bag: the report topics already read, keyed (controller, user), other bags are read here;
    incomplete: a line per trial or calibration that did not complete, incomplete_by: their count per
    (user, controller). Returns the report's text."""
    incomplete_by = incomplete_by or {}
    ctrls = ["CC"] + args.variants
    breakdown, stops, adaptation = metrics.Breakdown(), {}, {}
    for u in args.users:
        for ctrl in ctrls:
            if u not in bags[ctrl]:
                breakdown.add(u, ctrl, {})
                continue
            raw = raw_by_bag.get((ctrl, u)) or analysis.read_bag(bags[ctrl][u], extra=topics.TRIAL_REPORT)[1]
            trials = metrics.trials_from(raw[topics.SIM_USER], raw[topics.COMMAND])
            breakdown.add(u, ctrl, trials, raw[topics.SAFETY])
            stops[(u, ctrl)] = metrics.false_stops(trials, raw[topics.SAFETY])
            adapted = metrics.adaptation_summary(raw.get(topics.CONTROLLER, []))
            if adapted is not None and ctrl != "CC":
                adaptation[(u, ctrl)] = adapted
    names = figures.plot_tasks(out, breakdown.first, args.tasks)
    lowered = {}
    for v in args.variants:
        verdict = []
        for u in args.users:
            for d in ("S", "R"):
                cc, pc = breakdown.t3[u][(d, "CC")]["abs"], breakdown.t3[u][(d, v)]["abs"]
                verdict.append((u, d, bool(np.isfinite(cc) and np.isfinite(pc) and pc < cc)))
        lowered[v] = (all(ok for _, _, ok in verdict), ["user %s %s" % (u, d) for u, d, ok in verdict if not ok])
    goal = [v for v in args.variants if v != "PC-paper"]
    target_rows = {v: tables.targets(breakdown.t3, breakdown.motion, incomplete_by, args.users, v) for v in goal}
    analysed = {u: exp1[u] for u in args.users if u in exp1}
    lines = ["# Simulated walker trials",
             "",
             "**These figures come from a simulation**, not from people: virtual one-handed users "
             "(config/sim/virtual_users.yaml, built from the paper's Tables I and III) walking a simulated Ranger "
             "Mini V3, measured by a simulated Axia80 and camera, through the real fuzzy_walker nodelets. They "
             "show what the stack does with such users, not what a participant would feel.",
             "",
             "Run: `%s`, %d repetition(s) per task, users %s, tasks %s, seed %d, clock %.1fx real time." % (
                 " ".join(sys.argv), args.reps, ",".join(map(str, args.users)), ",".join(args.tasks), args.seed,
                 args.speed),
             "", "Controllers: CC, the conventional torque-only admittance law (Experiment 1); %s." % "; ".join(
                 describe(v) for v in args.variants),
             "", "Posture drift after calibration (Experiment 2 only): %s." % (
                 "%.2f deg/min, carried over each session's trials" % args.posture_drift if args.posture_drift
                 else "none (the default)"),
             "", "Scenario: %s." % scenario_text(args),
             "", "## Experiment 1 (conventional controller)", "",
             tables.format_table1(analysed), tables.format_table2(analysed),
             "Thresholds derived per user and variant: `thresholds/userN_<variant>.yaml`.", "",
             tables.format_terms(analysed, sorted({(VARIANTS[v].rule, VARIANTS[v].source) for v in fuzzy(args.variants)})),
             "## Experiment 2 (the fuzzy controllers with those thresholds)", "",
             tables.format_table3(breakdown.t3, ctrls)]
    for v in args.variants:
        ok, missed = lowered[v]
        lines.append("%s lowers the mean |wrist torque| for the straight and right-turn tasks for every user: **%s**."
                     % (v, "yes" if ok else "no: " + ", ".join(missed)))
    lines += ["", tables.format_motion(breakdown.motion, ctrls), tables.format_safety(breakdown.safety, stops),
              tables.format_adaptation(adaptation)]
    lines += [tables.format_targets(target_rows[v], v) for v in goal]
    lines += ["## Figures", ""] + ["![%s](%s)" % (f, f) for f in names]
    if incomplete:
        lines += ["", "## Not completed", "",
                  "The trial time limit (40 s + 8 s per metre of course) passed before the walker crossed the "
                  "finish line within 1 m of the course, or Experiment 1 gave no usable thresholds:", ""]
        lines += ["- " + f for f in incomplete]
    text = "\n".join(lines) + "\n"
    write_atomic(os.path.join(out, "report.md"), text)
    summary = {"users": args.users, "tasks": args.tasks, "repetitions": args.reps, "seed": args.seed,
               "controllers": ctrls, "not_completed": incomplete, "not_completed_by": by_key(incomplete_by),
               "lowers_S_and_R_for_every_user": {v: lowered[v][0] for v in args.variants},
               "targets": {v: [{"target": t, "user": u, "met": m, "figure": f} for t, u, m, f in target_rows[v]]
                           for v in goal},
               "table1": {u: {d: exp1[u]["table1"][d]["angle"] for d in "LSR"} for u in exp1},
               "table2": {u: {k: exp1[u]["table2"][k]["mean"] for k in ("SL", "SR")} for u in exp1},
               "table3": {u: by_key(breakdown.t3[u]) for u in breakdown.t3},
               "motion": by_key(breakdown.motion), "safety": by_key(breakdown.safety), "false_stops": by_key(stops),
               "adaptation": by_key(adaptation), "posture_drift": args.posture_drift,
               "scenario": scenario_text(args),
               "false_stop_count": sum(len(v) for v in stops.values())}
    write_atomic(os.path.join(out, "summary.json"), json.dumps(summary, indent=1, default=float))
    return text


def write_seeds_report(root, summaries):
    """seeds.md in root: the tables over the runs' summary.json dicts (one per seed). Returns its text."""
    text = "# Simulated walker trials over seeds\n\n" + tables.format_seeds(metrics.aggregate(summaries),
                                                                        [s["seed"] for s in summaries])
    write_atomic(os.path.join(root, "seeds.md"), text)
    return text


# ------------------------------------------------------------------ a participant's session

TORQUE_TEXT = {"grip": "the grip torque ft/handle grip_torque, the working hand's own torque about its grip (the "
                       "sensor's minus the push's lever arm)",
               "sensor": "the sensor's z torque ft/handle yaw_torque (no grip torque recorded)",
               "mixed": "the grip torque where recorded, otherwise the sensor's z torque",
               None: "none recorded"}


def session_data(folder):
    """A session folder read once: its manifest, the kept Experiment-1 series and their analysis (or why not),
    every kept trial's recording and the trials and safety states by controller. The session's report and the
    cohort report (fuzzy_walker.cohort) both start here."""
    m = Manifest.load(folder)
    d = m.data
    pid, side = d["participant"], d["side"]
    # every kept trial's bag read once: the Experiment-1 analysis's inputs, and what Table III and the rest read
    exp1_series, refusal, recordings = [], None, []
    for a in m.kept():
        path, series = os.path.join(folder, a["bag"]), None
        if a["experiment"] == 1 and refusal is None:
            try:
                series, raw = analysis.read_bag(path, extra=topics.SESSION_REPORT)
                exp1_series.append(series)
            except analysis.AnalysisError as e:
                refusal = e
        if series is None:
            raw = analysis.read_bag(path, extra=topics.SESSION_REPORT, require=False)[1]
        recordings.append((a, raw))
    result = None
    if refusal is None:
        try:
            result = analysis.analyse(analysis.merge_series(exp1_series), side=side)
        except analysis.AnalysisError as e:
            refusal = e
    trials, safety, torque_src = {}, {}, None
    for a, raw in recordings:
        if not m.compared(a):  # a counterbalanced order's calibration block: it calibrates, it is not compared
            continue
        # the F/T samples and the odometry at their own stamps, the command and the rule at their arrival
        handle, odom = ([(msg.header.stamp.to_sec(), msg) for _, msg in raw[t]] for t in (topics.HANDLE, topics.ODOM))
        src = "grip" if any(math.isfinite(msg.grip_torque) for _, msg in handle) else "sensor"
        torque_src = src if torque_src in (None, src) else "mixed"
        trial = metrics.trial_from_recording(handle, odom, raw[topics.COMMAND], a["task"], a["controller"], pid, src)
        if trial is not None:
            trials.setdefault(a["controller"], {})[(a["task"], a["repetition"])] = trial
        safety.setdefault(a["controller"], []).extend(raw[topics.SAFETY])
    return {"manifest": m, "exp1_series": exp1_series, "result": result, "refusal": refusal,
            "recordings": recordings, "trials": trials, "safety": safety, "torque": torque_src}


def add_session(breakdown, s):
    """One session's trials (session_data) into `breakdown`, under its participant id."""
    pid = s["manifest"].data["participant"]
    for c in CONTROLLERS:
        breakdown.add(pid, c, s["trials"].get(c, {}),
                      sorted(s["safety"][c], key=lambda x: x[0]) if c in s["trials"] else None)


def write_session_report(folder):
    """report.md, its figures and summary.json of the session in `folder`, from the folder alone. Returns the
    report's text."""
    from fuzzy_walker import protocol_report
    s = session_data(folder)
    d = s["manifest"].data
    pid, side = d["participant"], d["side"]
    lines = ["# Session %s" % pid, "",
             "Participant %s, working arm %s, tasks %s, %d repetition(s), started %s; phase: %s." % (
                 pid, side, ",".join(d["tasks"]), d["repetitions"], d["created"], d["phase"]), ""]
    result, refusal, recordings, torque_src = s["result"], s["refusal"], s["recordings"], s["torque"]
    if refusal is not None:
        lines += ["Experiment 1 cannot be analysed: %s" % refusal, ""]
    else:
        lines += ["## Experiment 1 (conventional controller)", "", tables.format_table1({pid: result}),
                  protocol_report.SAMPLE_LEVEL, "", protocol_report.format_per_trial(
                      protocol_report.per_trial_table1(s["exp1_series"], side)),
                  tables.format_table2({pid: result}), tables.format_terms({pid: result})]
    cal = d.get("calibration")
    if cal:
        lines += ["Profile in Experiment 2: `%s` (%s widths, %s torque)." % (cal["file"], cal["width_rule"],
                                                                           cal["torque_source"]), ""]
    elif d.get("refusal"):
        lines += ["The calibration was refused, so there was no Experiment 2: %s" % d["refusal"], ""]
    breakdown = metrics.Breakdown()
    add_session(breakdown, s)
    heading = "## Experiment 2 (the fuzzy controller) against Experiment 1" if d.get("order", "paper") == "paper" \
        else "## Experiment 2: the fuzzy controller against the conventional one (order %s)" % d["order"]
    lines += [heading, "",
              "Wrist torque: %s." % TORQUE_TEXT[torque_src], "",
              tables.format_table3(breakdown.t3, list(CONTROLLERS), side),
              tables.format_motion(breakdown.motion, list(CONTROLLERS)), tables.format_safety(breakdown.safety)]
    lines += [tables.markdown_table("**Comfort** (the participant's Likert rating, 1 very uncomfortable - 5 very "
                                    "comfortable).", ["Controller", "rating"],
                                    [[CONTROLLERS[c], protocol_report.rating_text(d["likert"].get(c))]
                                     for c in CONTROLLERS]),
              tables.markdown_table("## Trials", ["trial", "attempt", "controller", "status", "duration [s]",
                                                  "notes / reason"],
                                    [[a["id"], a["attempt"], a["controller"], a["status"],
                                      "%.1f" % (a["end"] - a["start"]) if a.get("end") else "-",
                                      "; ".join(x for x in (a.get("notes"), a.get("reason")) if x) or "-"]
                                     for a in d["attempts"]])]
    lines += protocol_report.sections(d)
    names = figures.plot_tasks(folder, breakdown.first, d["tasks"], "session %s" % pid, "participant")
    lines += ["## Figures", "", "Path from the base's odometry against the paper's course laid out from the "
              "start pose (only as good as the odometry and the course on the floor).", ""]
    lines += ["![%s](%s)" % (f, f) for f in names]
    text = "\n".join(lines) + "\n"
    summary = {"participant": pid, "trials": [(a["id"], a["attempt"]) for a, _ in recordings],
               "table3": by_key(breakdown.t3[pid]), "motion": by_key(breakdown.motion), "likert": d["likert"],
               "torque": torque_src, "phase": d["phase"]}
    write_atomic(os.path.join(folder, "report.md"), text)
    write_atomic(os.path.join(folder, "summary.json"), json.dumps(summary, indent=1, default=float))
    return text
