"""The simulated world around a simulated walker graph (sim_trial.launch): the clock (sim.clock), the virtual
one-handed user on the handle (sim.model), pushing and twisting through the simulated sensor's wrench
(sim/ft_wrench), and the body-tracking camera (sim.camera) that sees that user (body/skeleton_raw).

The base's true pose (sim/base_pose) is the course's frame: each trial measures the user's progress from the
pose it starts at. The simulated trials (trial) and the simulated participant (sim_participant) drive it.
"""
import math
import time

import numpy as np
import yaml

from fuzzy_walker.paths import package_file
from fuzzy_walker.sim import model
from fuzzy_walker.sim.camera import SimCamera
from fuzzy_walker.sim.clock import DT, SimClock, log
from fuzzy_walker.sim.skeleton import body18, in_frame, skeleton_message

CAMERA_FRAME = "zed2i_left_camera_frame"  # the frame the camera path publishes skeletons in (walker.urdf)
READY_TIMEOUT = 90.0  # [s, wall] for the graph to report healthy inputs and base
ARM_TIMEOUT = 30.0  # [s, wall] for the walker to arm before a trial
POSE_WAIT = 0.05  # [s, wall] for the simulated base's pose of a clock step


class SimWorld:
    def __init__(self, seed, speed, posture_drift=0.0, grip_offset=0.0, max_wrist=None):
        """seed: the run's (each trial's user and camera noise derive from it); speed: simulated seconds per
        wall second; posture_drift [deg/min]: each user's posture drift after calibration (Experiment 2);
        grip_offset [m] and max_wrist [N m]: the grip-offset and weaker-wrist scenarios (model.VirtualUser),
        in both experiments; 0 and None leave the virtual users as configured."""
        import rospy
        import tf2_ros
        from geometry_msgs.msg import Pose2D, WrenchStamped
        from nav_msgs.msg import Odometry
        from std_msgs.msg import Bool
        from fuzzy_walker.msg import ControllerState, SafetyState, SimUser, Skeleton

        import warnings
        warnings.filterwarnings("ignore", message="The publisher should be created with an explicit keyword",
                                category=SyntaxWarning)  # queue_size=None is meant: see sim.clock
        self.rospy, self.seed, self.posture_drift = rospy, seed, posture_drift
        self.grip_offset, self.max_wrist = grip_offset, max_wrist
        self.WrenchStamped, self.SimUser = WrenchStamped, SimUser
        rospy.init_node("trial_runner", disable_signals=True)
        # the virtual user and camera are synthetic sources: they never drive a real base
        from fuzzy_walker.synthetic_guard import SyntheticSourceGuard
        self.guard = SyntheticSourceGuard("trial_runner")
        # synchronous publishers, as the clock's (sim.clock)
        self.wrench_pub = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=None)
        self.skel_pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=None)
        self.user_pub = rospy.Publisher("sim/user", SimUser, queue_size=None)
        self.pose = None
        self.odom = None
        self.flags = {}
        self.safety = None
        self.pose_count = 0  # sim/base_pose messages so far: one per clock step (sim_trial.launch pose_rate)
        rospy.Subscriber("sim/base_pose", Pose2D, self._pose, tcp_nodelay=True)
        rospy.Subscriber("base/odom", Odometry, lambda m: setattr(self, "odom", (m.twist.twist.linear.x, m.twist.twist.angular.z)))
        rospy.Subscriber("ft/healthy", Bool, lambda m: self.flags.__setitem__("ft", m.data))
        rospy.Subscriber("base/healthy", Bool, lambda m: self.flags.__setitem__("base", m.data))
        # at the control rate: only until the graph is ready (deserialising it costs the simulated clock)
        self.state_sub = rospy.Subscriber("controller/state", ControllerState,
                                          lambda m: self.flags.__setitem__("handle", m.handle_valid))
        rospy.Subscriber("safety/state", SafetyState, lambda m: setattr(self, "safety", m))
        self.clock = SimClock(speed)
        self.tf = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf)
        self.cfg = yaml.safe_load(open(package_file("config", "sim", "virtual_users.yaml")))
        self.cam_tf = None
        self.standing_angle = 25.0
        self.body = None
        self.camera = SimCamera(np.random.default_rng(seed))
        self.sim_time_total = 0.0
        self.pose_late = 0  # clock steps whose pose did not come within POSE_WAIT
        self.block_start = 0.0  # [s, simulated] when the current block of trials began (posture drift)

    @property
    def t(self):
        """The simulated time [s]."""
        return self.clock.t

    @property
    def t_next(self):
        """The simulated time [s] of the coming step: what the user and the camera do for it is published before
        the clock moves there (sim.clock's handover), so the graph's timers of that step find it."""
        return self.clock.t + DT

    def meet(self, user_id):
        """The virtual user user_id (config/sim/virtual_users.yaml) stands behind the walker from now on."""
        ucfg = self.cfg["users"][user_id]
        self.body = ucfg.get("anthropometrics")
        self.standing_angle = ucfg["angle"]["S"][0]
        return ucfg

    def _pose(self, m):
        self.pose = (m.x, m.y, m.theta)
        self.pose_count += 1

    # ---------------------------------------------------------------- clock and I/O
    def advance(self):
        self.guard.check()
        self.clock.tick()

    def wait_pose(self, count, limit=POSE_WAIT):
        """After a clock step: wait until the base has published a pose since `count` (its physics has run that
        step), up to `limit` [s, wall], so the user steps on the step's pose and not, as the host's load
        decides, on the one before. False when none came (then the newest there is)."""
        wall0 = time.monotonic()
        while self.pose_count <= count:
            if time.monotonic() - wall0 > limit:
                self.pose_late += 1
                return False
            time.sleep(0.0002)
        return True

    def stand(self):
        """One tick with the user standing behind the walker, hands off: the sensor samples an empty handle."""
        self.publish_wrench(0.0, 0.0)
        self.camera_step(self.standing_angle)
        self.advance()

    def let_go(self, seconds):
        """The clock runs on for `seconds` [simulated] with nothing on the handle and the camera not stepped (a
        bag's last messages reach its recorder meanwhile)."""
        for _ in range(int(seconds / DT)):
            self.publish_wrench(0.0, 0.0)
            self.advance()

    def publish_wrench(self, push, torque, load=0.0, lever=None):
        """The wrench on the sensor of a right hand at (0, -lever, 0) (default: the grip point, handle_offset)
        pushing forward, leaning down with `load` and twisting: the push's lever arm is already in `torque`
        (model.unintended_torque); the lean's gives the roll torque r x F."""
        if not self.guard.allowed():
            return
        m = self.WrenchStamped()
        m.header.stamp = self.rospy.Time.from_sec(self.t_next)  # when it is on the handle: the sensor samples it then
        w = m.wrench
        w.force.x = push
        w.force.z = -load
        w.torque.x = (self.cfg["handle_offset"] if lever is None else lever) * load  # (0, -d, 0) x (0, 0, -load)
        w.torque.z = torque
        self.wrench_pub.publish(m)
        self.clock.graph.sent()

    def camera_step(self, angle):
        """The camera at the coming step (t_next): a capture when one is due, and the frames ready by then."""
        t = self.t_next
        if self.camera.due(t):
            self.camera.capture(t, body18(angle, self.body))
        for stamp, joints in self.camera.ready(t):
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
    def wait_ready(self, timeout=READY_TIMEOUT):
        """Run the clock with the user standing still until the graph reports healthy inputs and base."""
        wall0 = time.monotonic()
        while time.monotonic() - wall0 < timeout:
            self.stand()
            ok = self.flags.get("ft") and self.flags.get("base") and self.flags.get("handle") and self.pose is not None
            # the walker starts disarmed: ready is nothing in the way of arming it (no fault latched)
            if ok and self.safety is not None and self.safety.rule in ("ok", "no_hand", "disarmed") and \
                    not self.safety.latched:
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

    def arm(self, wait=ARM_TIMEOUT):
        """The experimenter's step before a trial, with the user's hands off the handle: tare and arm
        (walker_client.arm), the clock running between the attempts so that the graph sees the tare."""
        from fuzzy_walker import walker_client

        def stand_a_while():
            for _ in range(int(0.1 / DT)):
                self.stand()
        for _ in range(int(0.5 / DT)):  # the tare's samples: an empty handle
            self.stand()
        walker_client.arm(tare=True, wait=wait, pause=stand_a_while)

    def disarm(self):
        """The experimenter's step after a trial: the walker disarmed, so it stays still until armed again."""
        from fuzzy_walker import walker_client
        walker_client.disarm()

    def wait_armed(self, limit=ARM_TIMEOUT):
        """The user stands, hands off, until the walker is armed (safety/state), as a participant waits for the
        experimenter; False after `limit` [s, wall]."""
        wall0 = time.monotonic()
        while time.monotonic() - wall0 < limit:
            if self.safety is not None and self.safety.armed:
                return True
            self.stand()
        return False

    def run_trial(self, user_id, task, rep, ctrl):
        """The virtual user walks `task` once, with the behaviour the controller `ctrl` asks of it (CC, or a fuzzy
        variant: PC), publishing sim/user at 50 Hz; until it has let go and the walker stopped, or the time limit.
        Returns completed, sim [s], wall [s] and progress [m]."""
        ucfg = self.meet(user_id)
        self.settle()
        if not self.wait_armed():
            raise RuntimeError("the walker was not armed within %.0f s for user %d's %s: the experimenter arms it "
                               "before each trial (safety/arm)" % (ARM_TIMEOUT, user_id, task))
        seed = self.seed * 100000 + user_id * 1000 + model.TASKS.index(task) * 100 + rep
        # every fuzzy variant meets the same virtual user: one told the walker reads the shoulder (PC); under a
        # torque-only baseline the wrist steers as under CC, its feed-forward countering the push's lever arm in
        # the torque that law reads: on the grip torque only what a mis-set grip point leaves (grip_offset)
        from fuzzy_walker.controllers import BASELINES
        behaviour = "CC" if ctrl == "CC" or ctrl in BASELINES else "PC"
        read_lever = self.grip_offset if BASELINES.get(ctrl, {}).get("torque_source") == "grip" else None
        # the optional posture drift runs from the block's start, after the calibration (Experiment 2 only)
        drift = self.posture_drift / 60.0 if ctrl != "CC" else 0.0  # [deg/s]
        offset = drift * (self.t - self.block_start) if drift else 0.0
        user = model.VirtualUser(ucfg, self.cfg["common"], self.cfg["handle_offset"], task, behaviour, seed,
                                 posture_offset=offset, posture_drift=drift, grip_offset=self.grip_offset,
                                 read_lever=read_lever, max_wrist=self.max_wrist)
        self.camera.rng = np.random.default_rng(seed + 7)
        x0, y0, yaw0 = self.pose
        c, s = math.cos(yaw0), math.sin(yaw0)
        start, wall0 = self.t, time.monotonic()
        limit = 40.0 + 8.0 * model.Course(task).length
        still, step, o = 0.0, 0, None
        completed, disarmed = False, ""
        while self.t - start < limit:
            # the user's step for the coming clock step, on the newest pose, published before the clock moves
            step += 1
            x, y, yaw = self.pose
            dx, dy = x - x0, y - y0
            pose_c = (c * dx + s * dy, -s * dx + c * dy, model.wrap(yaw - yaw0))
            t1 = self.t_next
            o = user.step(t1, pose_c, DT)
            self.publish_wrench(o["push_force"], o["handle_torque"], o["vertical_load"], user.d)
            self.camera_step(o["abduction_deg"])
            if step % 2 == 0:  # 50 Hz, the paper's recording rate
                m = self.SimUser()
                m.header.stamp = self.rospy.Time.from_sec(t1)
                m.user, m.task, m.repetition, m.controller, m.phase = user_id, task, rep, ctrl, o["phase"]
                m.push_force, m.wrist_torque = o["push_force"], o["wrist_torque"]
                m.vertical_load = o["vertical_load"]
                m.unintended_torque, m.handle_torque = o["unintended_torque"], o["handle_torque"]
                m.abduction_deg, m.desired_yaw_rate = o["abduction_deg"], o["desired_yaw_rate"]
                m.progress, m.path_error = o["progress"], o["path_error"]
                m.x, m.y, m.yaw, m.released = pose_c[0], pose_c[1], pose_c[2], o["released"]
                self.user_pub.publish(m)
            count = self.pose_count
            self.advance()
            self.wait_pose(count)
            if not disarmed and self.safety is not None and not self.safety.armed:
                disarmed = self.safety.latched or self.safety.reason  # the walker stopped for good: say why
                log("trial: user %d %s rep %d %s: disarmed at %.1f m: %s" % (user_id, task, rep, ctrl, o["progress"],
                                                                             disarmed))
            if o["released"]:
                completed = True
                v, w = self.odom or (0.0, 0.0)
                still = still + DT if abs(v) < 0.02 else 0.0
                if still >= 0.3:
                    break
        sim = self.t - start
        wall = time.monotonic() - wall0
        self.sim_time_total += sim
        return {"completed": completed, "sim": sim, "wall": wall, "progress": o["progress"] if o else 0.0,
                "disarmed": disarmed}
