#!/usr/bin/env python3
"""Simulated walker trials reproducing the paper's two experiments, end to end, on the real stack.

  rosrun fuzzy_walker trial [--full] [--users 1,2,3,4,5] [--tasks S,SL,SR] [--reps N] [--speed X]
                            [--seed N | --seeds 1,2,3] [--variants PC-paper,PC-improved | ablation]
                            [--posture-drift DEG_PER_MIN] [--grip-offset M] [--max-wrist NM]
                            [--out-root DIR] [--rviz]

Starts its own ROS master and launch/sim_trial.launch (simulated Axia80 over RDT/UDP read by the FtDriver
nodelet, simulated Ranger Mini V3 on the in-process CAN wire behind the RangerBase nodelet, the whole walker
graph in one manager), owns /clock and advances it `--speed` times faster than real time, and plays the
virtual one-handed users (fuzzy_walker.sim.model) and the camera (fuzzy_walker.sim.camera).
1. Experiment 1: conventional controller, each user x task x repetition, one rosbag per user;
2. analysis as in the paper (fuzzy_walker.analysis, the same code as `calibrate`): Tables I and II and, per
   fuzzy variant, the thresholds, written as config/users-style YAML;
3. Experiment 2: each fuzzy variant with its thresholds, same tasks: PC-paper (the paper's law and
   calibration) and PC-improved (grip torque, spread widths); the ablation's variants on request
   (--variants ablation: each change alone, all together, the abduction window, the turn smoothing), and
   optionally with the virtual users' posture drifting after calibration (--posture-drift);
4. report.md with Tables I-III for all of them, motion and safety metrics, the targets and PNG figures.
With --seeds, one such run per seed and seeds.md with the tables over the seeds.
Everything goes to a new timestamped folder under --out-root; nothing earlier is overwritten.
Exit status: 0 when the protocol ran and the report was written (a trial a virtual user did not finish is a
result, listed in the report), 1 when the graph or the recording failed.
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys
import time

from fuzzy_walker import analysis, calibration, graph, report, topics, walker_client
from fuzzy_walker.controllers import ABLATION, BASELINES, CONVENTIONAL, DEFAULT, DEFAULT_ABDUCTION_WINDOW, VARIANTS, fuzzy
from fuzzy_walker.recording import Recorder
from fuzzy_walker.runfolder import RecordingFailed, new_run_folder, write_atomic
from fuzzy_walker.sim import model
from fuzzy_walker.sim.clock import log
from fuzzy_walker.sim.world import SimWorld

FLUSH = 0.5  # [s, simulated] the clock runs on after a block's last trial, so its last messages reach the bag


class Protocol:
    """The paper's protocol on the simulated walker graph: a block of trials per user and controller, each in
    one bag; the Experiment-1 analysis and each variant's thresholds between the experiments."""

    def __init__(self, args, out, world):
        self.args, self.out, self.world = args, out, world
        self.ctrls = ["CC"] + args.variants
        self.total = len(self.ctrls) * len(args.users) * len(args.tasks) * args.reps
        self.done = 0
        self.incomplete, self.incomplete_by = [], {}  # what did not complete: a line each, a count per (user, ctrl)
        self.exp1, self.profiles, self.raw = {}, {}, {}  # per user; per (user, variant); report topics per (ctrl, user)
        self.bags = {c: {} for c in self.ctrls}

    def block(self, u, ctrl):
        """Every task x repetition of user u with the controller in force (ctrl), recorded in one bag."""
        exp = 1 if ctrl == "CC" else 2
        bag = os.path.join(self.out, "bags", "exp1_user%d.bag" % u if exp == 1 else "exp2_user%d_%s.bag" % (u, ctrl))
        rec = Recorder(bag, topics.TRIAL_BAG, "trial", wait=self.world.stand)
        self.world.block_start = self.world.t
        try:
            for task in self.args.tasks:
                for rep in range(1, self.args.reps + 1):
                    self.world.arm()
                    try:
                        res = self.world.run_trial(u, task, rep, ctrl)
                    finally:
                        self.world.disarm()
                    self.done += 1
                    status = "done" if res["completed"] else "NOT COMPLETED (%.1f m%s)" % (
                        res["progress"], ", disarmed: " + res["disarmed"] if res["disarmed"] else "")
                    log("[%2d/%d] exp%d user %d %-2s rep %d %s: %5.1f s simulated in %5.1f s wall  %s" % (
                        self.done, self.total, exp, u, task, rep, ctrl, res["sim"], res["wall"], status))
                    if not res["completed"]:  # an outcome, reported; not a failure of the run
                        self.incomplete_by[(u, ctrl)] = self.incomplete_by.get((u, ctrl), 0) + 1
                        self.incomplete.append("experiment %d (%s), user %d, %s, repetition %d: %.1f m of %.0f m in "
                                               "%.0f s%s" % (exp, ctrl, u, task, rep, res["progress"],
                                                             model.Course(task).length, res["sim"],
                                                             " (disarmed: %s)" % res["disarmed"] if res["disarmed"] else ""))
        finally:
            self.world.let_go(FLUSH)
            if not rec.stop():
                raise RecordingFailed("rosbag record left no bag %s (see %s.log)" % (bag, bag))
        self.bags[ctrl][u] = bag

    def experiment1(self, u):
        """User u's conventional-controller block, its analysis, and each variant's thresholds from it."""
        walker_client.reconfigure(dict(CONVENTIONAL, turn_time_constant=0.0))
        walker_client.reconfigure({"window": DEFAULT_ABDUCTION_WINDOW}, node="abduction_estimator")
        self.block(u, "CC")
        try:
            series, self.raw[("CC", u)] = analysis.read_bag(self.bags["CC"][u], extra=topics.TRIAL_REPORT)
            self.exp1[u] = analysis.analyse(series, side="right")
        except analysis.AnalysisError as e:
            log("trial: user %d: Experiment 1 cannot be analysed: %s" % (u, e))
            self.incomplete.append("user %d: no Experiment-1 analysis, so no Experiment 2 (%s)" % (u, e))
            return
        for v in fuzzy(self.args.variants):
            rule, source = VARIANTS[v].rule, VARIANTS[v].source
            try:
                self.profiles[(u, v)] = calibration.profile_from(self.exp1[u], rule, source)
            except analysis.AnalysisError as e:
                log("trial: user %d: Experiment 1 cannot calibrate %s: %s" % (u, v, e))
                self.incomplete.append("user %d: no %s thresholds, so no %s trials (%s)" % (u, v, v, e))
                self.incomplete_by[(u, v)] = len(self.args.tasks) * self.args.reps
                continue
            path = os.path.join(self.out, "thresholds", "user%d_%s.yaml" % (u, v))
            write_atomic(path, calibration.profile_yaml(self.profiles[(u, v)], os.path.basename(self.bags["CC"][u]), rule))
            log("trial: user %d %s thresholds -> %s" % (u, v, path))
            for n in self.profiles[(u, v)].get("notes", []):
                log("trial: user %d %s: %s" % (u, v, n))

    def experiment2(self, u, v):
        """User u's block with controller v: a baseline (no calibration), or a fuzzy variant with its thresholds
        from the calibration (no rules or learnt offset of an earlier variant carried over)."""
        if v in BASELINES:
            walker_client.reconfigure(dict(BASELINES[v], turn_time_constant=0.0))
            walker_client.reconfigure({"window": DEFAULT_ABDUCTION_WINDOW}, node="abduction_estimator")
        else:
            walker_client.reconfigure(VARIANTS[v].params(self.profiles[(u, v)]))
            walker_client.reset_adaptation()
            walker_client.reconfigure({"window": VARIANTS[v].window}, node="abduction_estimator")
        self.block(u, v)

    def run(self):
        wall_start = time.monotonic()
        for u in self.args.users:
            self.experiment1(u)
        for u in self.args.users:
            for v in self.args.variants:
                if v in BASELINES or (u, v) in self.profiles:
                    self.experiment2(u, v)
        wall = time.monotonic() - wall_start
        g = self.world.clock.graph
        log("trial: %.0f s simulated in %.0f s wall (%.1fx real time); the clock waited for the graph at %d ticks, "
            "%.1f s wall in all, and ran on without it %d time(s); handovers given up %d, poses late %d" % (
                self.world.sim_time_total, wall, self.world.sim_time_total / max(1e-9, wall), g.ticks, g.wall, g.lost,
                g.missed, self.world.pose_late))
        text = report.write_trial_report(self.out, self.args, self.exp1, self.bags, self.raw, self.incomplete,
                                         self.incomplete_by)
        print(text, flush=True)
        log("trial: report %s" % os.path.join(self.out, "report.md"))


def run(args):
    """One run in a new folder under --out-root, on a graph of its own; (exit status, the folder)."""
    out = new_run_folder(os.path.abspath(args.out_root), subfolders=("bags", "thresholds", "logs"))
    logs = os.path.join(out, "logs")
    log("trial: output in %s" % out)
    launch = graph.start_sim_graph(logs, args.speed, args.rviz)
    ok = False
    try:
        if not graph.wait_master():
            log("trial: no ROS master came up; see %s" % os.path.join(logs, "roslaunch.log"))
        else:
            world = SimWorld(args.seed, args.speed, args.posture_drift, args.grip_offset, args.max_wrist)
            log("trial: waiting for the graph (F/T driver, base, controllers) on the simulated clock")
            if world.wait_ready():
                Protocol(args, out, world).run()
                ok = True
    except (RuntimeError, OSError, RecordingFailed) as e:
        log("trial: stopped: %s (logs in %s)" % (e, logs))
    except KeyboardInterrupt:
        log("trial: interrupted; the walker graph is being stopped")
    finally:
        rc = launch.stop()
        log("trial: graph stopped (roslaunch exit %s)" % rc)
    return (0 if ok else 1), out


def seed_argv(argv, seed, root):
    """This run's arguments for one seed's run: without --seeds, --seed and --out-root, then those two set."""
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
        elif a in ("--seeds", "--out-root", "--seed"):
            skip = True
        elif not a.startswith(("--seeds=", "--out-root=", "--seed=")):
            out.append(a)
    return out + ["--seed", str(seed), "--out-root", root]


def run_seeds(args, argv):
    """One run per seed, each its own process (rospy initialises a node once per process), graph and folder,
    inside one folder; then the tables over the seeds (seeds.md). argv: this run's arguments."""
    root = new_run_folder(os.path.abspath(args.out_root))
    log("trial: seeds %s in %s" % (",".join(map(str, args.seeds)), root))
    summaries, rc = [], 0
    for seed in args.seeds:
        before = set(os.listdir(root))
        child = subprocess.Popen([sys.executable, "-m", "fuzzy_walker.trial"] + seed_argv(argv, seed, root))
        try:
            code = child.wait()
        except KeyboardInterrupt:
            log("trial: interrupted; stopping seed %d's run, no further seeds" % seed)
            child.send_signal(signal.SIGINT)  # it stops its graph (a second one from the terminal is ignored)
            child.wait()
            return 1
        rc = rc or code
        made = sorted(set(os.listdir(root)) - before)
        path = os.path.join(root, made[-1], "summary.json") if made else ""
        if code == 0 and os.path.exists(path):
            summaries.append(json.load(open(path)))
        else:
            log("trial: seed %d gave no summary (exit %d)" % (seed, code))
    if not summaries:
        return rc or 1
    print(report.write_seeds_report(root, summaries), flush=True)
    log("trial: over seeds: %s" % os.path.join(root, "seeds.md"))
    return rc


def main():
    ap = argparse.ArgumentParser(prog="trial", description=__doc__.split("\n\n")[0])
    ap.add_argument("--full", action="store_true", help="the paper's five repetitions per task")
    ap.add_argument("--reps", type=int, default=None, help="repetitions per task (default 1, 5 with --full)")
    ap.add_argument("--users", default="1,2,3,4,5", help="comma-separated paper users (1-5)")
    ap.add_argument("--tasks", default="S,SL,SR", help="comma-separated tasks: S, SL, SR")
    ap.add_argument("--speed", type=float, default=4.0, help="simulated seconds per wall second (default 4)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--seeds", default=None,
                    help="comma-separated seeds: one run each, then the tables over them (seeds.md)")
    ap.add_argument("--variants", default=DEFAULT,
                    help="controllers of Experiment 2 beside CC, comma-separated: %s; 'ablation' for all of them "
                         "(default %s)" % (", ".join(list(BASELINES) + list(VARIANTS)), DEFAULT))
    ap.add_argument("--posture-drift", type=float, default=0.0,
                    help="drift of every virtual user's posture after calibration [deg/min] (default 0: none)")
    ap.add_argument("--grip-offset", type=float, default=0.0,
                    help="scenario: every virtual user's hand pushes this far [m] further out than the configured "
                         "grip point, in both experiments (default 0: at it)")
    ap.add_argument("--max-wrist", type=float, default=None,
                    help="scenario: every virtual user's wrist strength [N m] instead of virtual_users.yaml's")
    ap.add_argument("--out-root", default=os.path.join(os.getcwd(), "fuzzy_walker_trials"))
    ap.add_argument("--rviz", action="store_true", help="show the graph in rviz (also rviz:=true)")
    argv = ["--rviz" if a == "rviz:=true" else a for a in sys.argv[1:] if a != "rviz:=false"]
    args = ap.parse_args(argv)
    graph.interrupt_on_signals()
    try:
        args.users = [int(u) for u in args.users.split(",")]
        args.tasks = [t.strip().upper() for t in args.tasks.split(",")]
    except ValueError:
        ap.error("--users takes numbers 1-5")
    if args.variants == "ablation":
        args.variants = ABLATION
    args.variants = [v.strip() for v in args.variants.split(",") if v.strip()]
    if not (math.isfinite(args.posture_drift) and abs(args.posture_drift) <= 5.0):
        ap.error("--posture-drift is in [-5, 5] deg/min")
    if not (math.isfinite(args.grip_offset) and abs(args.grip_offset) <= 0.2):
        ap.error("--grip-offset is in [-0.2, 0.2] m")
    if args.max_wrist is not None and not (math.isfinite(args.max_wrist) and 0.0 <= args.max_wrist <= 20.0):
        ap.error("--max-wrist is in [0, 20] N m")
    known = list(BASELINES) + list(VARIANTS)
    if not args.variants or any(v not in known for v in args.variants) or len(set(args.variants)) < len(args.variants):
        ap.error("--variants are one or more of %s" % ", ".join(known))
    if any(u not in (1, 2, 3, 4, 5) for u in args.users) or any(t not in model.TASKS for t in args.tasks):
        ap.error("--users are 1-5 and --tasks are S, SL, SR")
    args.reps = args.reps if args.reps is not None else (5 if args.full else 1)
    if args.reps < 1 or not (0.1 <= args.speed <= 10.0):
        ap.error("--reps >= 1 and 0.1 <= --speed <= 10")
    if args.seeds is not None:
        try:
            args.seeds = [int(x) for x in args.seeds.split(",") if x.strip()]
        except ValueError:
            ap.error("--seeds takes comma-separated integers")
        if not args.seeds or len(set(args.seeds)) < len(args.seeds):
            ap.error("--seeds takes one or more distinct integers")
        return run_seeds(args, argv)
    return run(args)[0]


if __name__ == "__main__":
    sys.exit(main())
