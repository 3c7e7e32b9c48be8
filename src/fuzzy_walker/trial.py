#!/usr/bin/env python3
"""Simulated walker trials reproducing the paper's two experiments, end to end, on the real stack.

  rosrun fuzzy_walker trial [--full] [--users 1,2,3,4,5] [--tasks S,SL,SR] [--reps N] [--speed X]
                            [--seed N | --seeds 1,2,3] [--variants PC-paper,PC-improved | ablation]
                            [--posture-drift DEG_PER_MIN] [--out-root DIR] [--rviz]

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

import numpy as np
import yaml

from fuzzy_walker import analysis, calibration, graph, report, topics, walker_client
from fuzzy_walker.controllers import ABLATION, CONVENTIONAL, DEFAULT_ABDUCTION_WINDOW, VARIANTS
from fuzzy_walker.paths import package_file
from fuzzy_walker.recording import Recorder
from fuzzy_walker.runfolder import RecordingFailed, new_run_folder, write_atomic
from fuzzy_walker.sim import model
from fuzzy_walker.sim.camera import SimCamera
from fuzzy_walker.sim.skeleton import body18, in_frame, skeleton_message

CAMERA_FRAME = "zed2i_left_camera_frame"  # the frame the camera path publishes skeletons in (walker.urdf)
DT = 0.01  # [s] simulated-clock step: 100 Hz ticks drive the 50 Hz timers of the graph
# The clock waits for the graph: it does not run more than GRAPH_LAG [s, simulated] past the newest handle sample
# the graph has published (ft/handle's stamp), for up to GRAPH_WAIT [s, wall] per tick. A loaded machine that
# starves the F/T chain (the simulated sensor, the driver's thread) then slows the simulation instead of making
# the supervisor see a stale handle that a real walker, whose sensor does not wait for the clock, would not
# see. GRAPH_LAG is well below the freshness limits sim_trial.launch sets (0.1 s at speed 1). A handle stream
# that stays behind for GRAPH_WAIT is a fault of the graph, not load: the clock then runs on, without waiting,
# until the stream catches up again, so the graph's own reaction to it shows.
GRAPH_LAG = 0.05
GRAPH_WAIT = 1.0
FLUSH = 0.5  # [s, simulated] the clock runs on after a block's last trial, so its last messages reach the bag


def header_stamp(buff):
    """The stamp [s] of a serialised message that starts with a std_msgs/Header (seq, stamp.secs, stamp.nsecs,
    little-endian uint32), or None for a buffer too short to hold one or nanoseconds past a second."""
    import struct
    if buff is None or len(buff) < 12:
        return None
    _, secs, nsecs = struct.unpack_from("<III", buff, 0)
    return secs + 1e-9 * nsecs if nsecs < 1000000000 else None


class GraphFollower:
    """Holds the simulated clock for the graph (see GRAPH_LAG). `stamp` [s, simulated] is the newest handle
    sample the graph has published; ticks, wall [s] and lost count the waits, their total and the give-ups."""

    def __init__(self, lag=None, wait=None):
        self.lag = GRAPH_LAG if lag is None else lag
        self.wait = GRAPH_WAIT if wait is None else wait
        self.stamp = None
        self.behind = False  # the handle stream stayed behind for `wait`: the clock runs on until it catches up
        self.ticks, self.wall, self.lost = 0, 0.0, 0

    def hold(self, t):
        """Before the clock moves on from t [s, simulated]: wait while the graph is more than `lag` behind, up to
        `wait` [s, wall]. True when it waited."""
        if self.stamp is None:
            return False  # no stream yet: nothing to follow
        if self.behind:
            if t - self.stamp <= self.lag:
                self.behind = False
                log("trial: the graph's handle samples caught up with the clock at t=%.2f s" % t)
            return False
        if t - self.stamp <= self.lag:
            return False
        wall0 = time.monotonic()
        while t - self.stamp > self.lag:
            if time.monotonic() - wall0 > self.wait:
                self.behind = True
                self.lost += 1
                log("trial: the graph's handle samples are %.2f s behind the clock at t=%.2f s after a %.1f s wait; "
                    "the clock runs on" % (t - self.stamp, t, self.wait))
                break
            time.sleep(0.0005)
        self.ticks += 1
        self.wall += time.monotonic() - wall0
        return True


def log(msg):
    print(msg, flush=True)


class Runner:
    def __init__(self, args):
        import rospy
        import tf2_ros
        from geometry_msgs.msg import Pose2D, WrenchStamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import Bool
        from fuzzy_walker.msg import ControllerState, SafetyState, SimUser, Skeleton

        import warnings
        warnings.filterwarnings("ignore", message="The publisher should be created with an explicit keyword",
                                category=SyntaxWarning)  # queue_size=None is meant: see below
        self.rospy, self.args = rospy, args
        self.Clock, self.WrenchStamped, self.SimUser = Clock, WrenchStamped, SimUser
        rospy.init_node("trial_runner", disable_signals=True)
        # the virtual user and camera are synthetic sources: they never drive a real base
        from fuzzy_walker.synthetic_guard import SyntheticSourceGuard
        self.guard = SyntheticSourceGuard("trial_runner")
        # synchronous (queue_size None): a queued publisher hands every message to a writer thread, and that GIL
        # hand-over a few hundred times per simulated second limits the clock rate
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=None)
        self.wrench_pub = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=None)
        self.skel_pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=None)
        self.user_pub = rospy.Publisher("sim/user", SimUser, queue_size=None)
        self.pose = None
        self.odom = None
        self.flags = {}
        self.safety = None
        rospy.Subscriber("sim/base_pose", Pose2D, lambda m: setattr(self, "pose", (m.x, m.y, m.theta)))
        rospy.Subscriber("base/odom", Odometry, lambda m: setattr(self, "odom", (m.twist.twist.linear.x, m.twist.twist.angular.z)))
        rospy.Subscriber("ft/healthy", Bool, lambda m: self.flags.__setitem__("ft", m.data))
        rospy.Subscriber("base/healthy", Bool, lambda m: self.flags.__setitem__("base", m.data))
        # at the control rate: only until the graph is ready (deserialising it costs the simulated clock)
        self.state_sub = rospy.Subscriber("controller/state", ControllerState,
                                          lambda m: self.flags.__setitem__("handle", m.handle_valid))
        rospy.Subscriber("safety/state", SafetyState, lambda m: setattr(self, "safety", m))
        # ft/handle at its 100 Hz as raw bytes: the header's stamp is all the clock needs (no deserialising)
        self.graph = GraphFollower()
        rospy.Subscriber("ft/handle", rospy.AnyMsg, self._handle_stamp, queue_size=1,
                         tcp_nodelay=True)
        self.tf = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf)
        self.t = 1.0
        self.sync_wall, self.sync_sim = time.monotonic(), self.t
        self.cfg = yaml.safe_load(open(package_file("config", "sim", "virtual_users.yaml")))
        self.cam_tf = None
        self.standing_angle = 25.0
        self.body = None
        self.camera = SimCamera(np.random.default_rng(args.seed))
        self.sim_time_total = 0.0
        self.wall_in_trials = 0.0
        self.session_start = 0.0  # [s, simulated] when the current session began (posture drift)

    # ---------------------------------------------------------------- clock and I/O
    def _handle_stamp(self, raw):
        stamp = header_stamp(getattr(raw, "_buff", None))
        if stamp is not None:
            self.graph.stamp = stamp

    def advance(self):
        self.guard.check()
        if self.graph.hold(self.t):
            self.sync_wall, self.sync_sim = time.monotonic(), self.t  # the pace restarts here: no rush to make up the wait
        self.t += DT
        msg = self.Clock()
        msg.clock = self.rospy.Time.from_sec(self.t)
        self.clock_pub.publish(msg)
        target = self.sync_wall + (self.t - self.sync_sim) / self.args.speed
        now = time.monotonic()
        if target > now:
            time.sleep(target - now)
        elif now - target > 0.5:  # cannot keep up: run as fast as possible from here
            self.sync_wall, self.sync_sim = now, self.t

    def stand(self):
        """One tick with the user standing behind the walker, hands off: the sensor samples an empty handle."""
        self.advance()
        self.publish_wrench(0.0, 0.0)
        self.camera_step(self.standing_angle)

    def let_go(self, seconds):
        """The clock runs on for `seconds` [simulated] with nothing on the handle and the camera not stepped (a
        bag's last messages reach its recorder meanwhile)."""
        for _ in range(int(seconds / DT)):
            self.advance()
            self.publish_wrench(0.0, 0.0)

    def publish_wrench(self, push, torque, load=0.0):
        """The wrench on the sensor of a right hand at the grip (0, -d, 0) pushing forward, leaning down with
        `load` and twisting: the push's lever arm is already in `torque` (model.unintended_torque); the lean's
        gives the roll torque r x F."""
        if not self.guard.allowed():
            return
        m = self.WrenchStamped()
        m.header.stamp = self.rospy.Time.from_sec(self.t)  # when it was on the handle: the sensor samples it then
        w = m.wrench
        w.force.x = push
        w.force.z = -load
        w.torque.x = self.cfg["handle_offset"] * load  # (0, -d, 0) x (0, 0, -load)
        w.torque.z = torque
        self.wrench_pub.publish(m)

    def camera_step(self, angle):
        if self.camera.due(self.t):
            self.camera.capture(self.t, body18(angle, self.body))
        for stamp, joints in self.camera.ready(self.t):
            self.publish_skeleton(stamp, joints)

    def publish_skeleton(self, stamp, joints):
        if not self.guard.allowed():
            return
        if self.cam_tf is None:
            try:
                self.cam_tf = self.tf.lookup_transform(CAMERA_FRAME, "base_link", self.rospy.Time(0)).transform
            except Exception:
                return
        self.skel_pub.publish(skeleton_message(in_frame(joints, self.cam_tf), self.rospy.Time.from_sec(stamp),
                                               CAMERA_FRAME))

    # ---------------------------------------------------------------- phases
    def wait_ready(self, timeout=90.0):
        """Run the clock with the user standing still until the graph reports healthy inputs and base."""
        wall0 = time.monotonic()
        while time.monotonic() - wall0 < timeout:
            self.stand()
            ok = self.flags.get("ft") and self.flags.get("base") and self.flags.get("handle") and self.pose is not None
            if ok and self.safety is not None and self.safety.rule in ("ok", "no_hand"):
                self.state_sub.unregister()
                return True
        log("trial: the graph did not become ready in %.0f s: ft/healthy %s, base/healthy %s, handle valid %s, "
            "safety %s" % (timeout, self.flags.get("ft"), self.flags.get("base"), self.flags.get("handle"),
                           self.safety.rule if self.safety else None))
        return False

    def settle(self, limit=15.0):
        """The user stands still (no push) until the walker has been at rest for 0.5 s."""
        t0, still = self.t, 0.0
        while self.t - t0 < limit:
            self.stand()
            v, w = self.odom or (0.0, 0.0)
            still = still + DT if abs(v) < 0.01 and abs(w) < 0.01 else 0.0
            if still >= 0.5:
                return True
        return False

    def run_trial(self, user_id, task, rep, ctrl):
        ucfg = self.cfg["users"][user_id]
        self.body = ucfg.get("anthropometrics")
        self.standing_angle = ucfg["angle"]["S"][0]
        self.settle()
        seed = self.args.seed * 100000 + user_id * 1000 + model.TASKS.index(task) * 100 + rep
        # every fuzzy variant meets the same virtual user: one told the walker reads the shoulder (PC)
        behaviour = "CC" if ctrl == "CC" else "PC"
        # the optional posture drift runs from the session's start, after the calibration (Experiment 2 only)
        drift = self.args.posture_drift / 60.0 if ctrl != "CC" else 0.0  # [deg/s]
        offset = drift * (self.t - self.session_start) if drift else 0.0
        user = model.VirtualUser(ucfg, self.cfg["common"], self.cfg["handle_offset"], task, behaviour, seed,
                                 posture_offset=offset, posture_drift=drift)
        self.camera.rng = np.random.default_rng(seed + 7)
        x0, y0, yaw0 = self.pose
        c, s = math.cos(yaw0), math.sin(yaw0)
        start, wall0 = self.t, time.monotonic()
        limit = 40.0 + 8.0 * model.Course(task).length
        still, step, o = 0.0, 0, None
        completed = False
        while self.t - start < limit:
            self.advance()
            step += 1
            x, y, yaw = self.pose
            dx, dy = x - x0, y - y0
            pose_c = (c * dx + s * dy, -s * dx + c * dy, model.wrap(yaw - yaw0))
            o = user.step(self.t, pose_c, DT)
            self.publish_wrench(o["push_force"], o["handle_torque"], o["vertical_load"])
            self.camera_step(o["abduction_deg"])
            if step % 2 == 0:  # 50 Hz, the paper's recording rate
                m = self.SimUser()
                m.header.stamp = self.rospy.Time.from_sec(self.t)
                m.user, m.task, m.repetition, m.controller, m.phase = user_id, task, rep, ctrl, o["phase"]
                m.push_force, m.wrist_torque = o["push_force"], o["wrist_torque"]
                m.vertical_load = o["vertical_load"]
                m.unintended_torque, m.handle_torque = o["unintended_torque"], o["handle_torque"]
                m.abduction_deg, m.desired_yaw_rate = o["abduction_deg"], o["desired_yaw_rate"]
                m.progress, m.path_error = o["progress"], o["path_error"]
                m.x, m.y, m.yaw, m.released = pose_c[0], pose_c[1], pose_c[2], o["released"]
                self.user_pub.publish(m)
            if o["released"]:
                completed = True
                v, w = self.odom or (0.0, 0.0)
                still = still + DT if abs(v) < 0.02 else 0.0
                if still >= 0.3:
                    break
        sim = self.t - start
        wall = time.monotonic() - wall0
        self.sim_time_total += sim
        self.wall_in_trials += wall
        return {"completed": completed, "sim": sim, "wall": wall, "progress": o["progress"] if o else 0.0}

def run(args):
    out = new_run_folder(os.path.abspath(args.out_root), subfolders=("bags", "thresholds", "logs"))
    log("trial: output in %s" % out)
    launch = graph.start_sim_graph(os.path.join(out, "logs"), args.speed, args.rviz)
    ok = False
    try:
        ok = protocol(args, out)
    except (RuntimeError, OSError, RecordingFailed) as e:
        log("trial: stopped: %s (logs in %s)" % (e, os.path.join(out, "logs")))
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


def protocol(args, out):
    if not graph.wait_master():
        log("trial: no ROS master came up; see %s" % os.path.join(out, "logs", "roslaunch.log"))
        return False
    r = Runner(args)
    log("trial: waiting for the graph (F/T driver, base, controllers) on the simulated clock")
    if not r.wait_ready():
        return False
    users, tasks, reps = args.users, args.tasks, args.reps
    ctrls = ["CC"] + args.variants
    total = len(ctrls) * len(users) * len(tasks) * reps
    done, incomplete, incomplete_by = 0, [], {}
    exp1, profiles, bags, raw = {}, {}, {c: {} for c in ctrls}, {}
    wall_start = time.monotonic()

    def session(u, ctrl):
        nonlocal done
        exp = 1 if ctrl == "CC" else 2
        bag = os.path.join(out, "bags", "exp1_user%d.bag" % u if exp == 1 else "exp2_user%d_%s.bag" % (u, ctrl))
        rec = Recorder(bag, topics.TRIAL_BAG, "trial", wait=r.stand)
        r.session_start = r.t
        try:
            for task in tasks:
                for rep in range(1, reps + 1):
                    res = r.run_trial(u, task, rep, ctrl)
                    done += 1
                    status = "done" if res["completed"] else "NOT COMPLETED (%.1f m)" % res["progress"]
                    log("[%2d/%d] exp%d user %d %-2s rep %d %s: %5.1f s simulated in %5.1f s wall  %s" % (
                        done, total, exp, u, task, rep, ctrl, res["sim"], res["wall"], status))
                    if not res["completed"]:  # an outcome, reported; not a failure of the run
                        incomplete_by[(u, ctrl)] = incomplete_by.get((u, ctrl), 0) + 1
                        incomplete.append("experiment %d (%s), user %d, %s, repetition %d: %.1f m of %.0f m in %.0f s" % (
                            exp, ctrl, u, task, rep, res["progress"], model.Course(task).length, res["sim"]))
        finally:
            r.let_go(FLUSH)
            if not rec.stop():
                raise RecordingFailed("rosbag record left no bag %s (see %s.log)" % (bag, bag))
        bags[ctrl][u] = bag

    for u in users:
        walker_client.reconfigure(dict(CONVENTIONAL, turn_time_constant=0.0))
        walker_client.reconfigure({"window": DEFAULT_ABDUCTION_WINDOW}, node="abduction_estimator")
        session(u, "CC")
        try:
            series, raw[("CC", u)] = analysis.read_bag(bags["CC"][u], extra=topics.TRIAL_REPORT)
            exp1[u] = analysis.analyse(series, side="right")
        except analysis.AnalysisError as e:
            log("trial: user %d: Experiment 1 cannot be analysed: %s" % (u, e))
            incomplete.append("user %d: no Experiment-1 analysis, so no Experiment 2 (%s)" % (u, e))
            continue
        for v in args.variants:
            rule, source = VARIANTS[v].rule, VARIANTS[v].source
            try:
                profiles[(u, v)] = calibration.profile_from(exp1[u], rule, source)
            except analysis.AnalysisError as e:
                log("trial: user %d: Experiment 1 cannot calibrate %s: %s" % (u, v, e))
                incomplete.append("user %d: no %s thresholds, so no %s trials (%s)" % (u, v, v, e))
                incomplete_by[(u, v)] = len(tasks) * reps
                continue
            path = os.path.join(out, "thresholds", "user%d_%s.yaml" % (u, v))
            write_atomic(path, calibration.profile_yaml(profiles[(u, v)], os.path.basename(bags["CC"][u]), rule))
            log("trial: user %d %s thresholds -> %s" % (u, v, path))
    for u in users:
        for v in args.variants:
            if (u, v) not in profiles:
                continue
            walker_client.reconfigure(VARIANTS[v].params(profiles[(u, v)]))  # no rules of an earlier variant
            walker_client.reset_adaptation()  # each session starts from its calibration
            walker_client.reconfigure({"window": VARIANTS[v].window}, node="abduction_estimator")
            session(u, v)
    log("trial: %.0f s simulated in %.0f s wall (%.1fx real time); the clock waited for the graph at %d ticks, "
        "%.1f s wall in all, and ran on without it %d time(s)" % (
            r.sim_time_total, time.monotonic() - wall_start, r.sim_time_total / max(1e-9, time.monotonic() - wall_start),
            r.graph.ticks, r.graph.wall, r.graph.lost))
    text = report.write_trial_report(out, args, exp1, bags, raw, incomplete, incomplete_by)
    print(text, flush=True)
    log("trial: report %s" % os.path.join(out, "report.md"))
    return True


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
    ap.add_argument("--variants", default="PC-paper,PC-improved",
                    help="fuzzy controllers of Experiment 2, comma-separated: %s; 'ablation' for all of them" % (
                        ", ".join(VARIANTS)))
    ap.add_argument("--posture-drift", type=float, default=0.0,
                    help="drift of every virtual user's posture after calibration [deg/min] (default 0: none)")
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
    if not args.variants or any(v not in VARIANTS for v in args.variants) or len(set(args.variants)) < len(args.variants):
        ap.error("--variants are one or more of %s" % ", ".join(VARIANTS))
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
