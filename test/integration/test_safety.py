#!/usr/bin/env python3
"""One safety rule per run (~fault): inject the fault into the running graph, assert that the base-bound
command (cmd/safe) reaches zero, or the degraded value, within 100 ms of the fault being detectable, and that
recovery happens only as documented: a latching fault, once cleared with the hand still pushing, moves the base
0 m until a person re-arms the walker; then (and for the hand's rules at once) from zero, under the acceleration
limit."""
import math
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import SafetyState
from geometry_msgs.msg import Pose2D, TwistStamped
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger

from walker_test_util import arm_walker, Collector

# fault -> (how to inject, how to clear, detection time [s] before the 100 ms reaction budget starts, rule); every
# rule but no_hand and vision_degraded latches (core/safety/supervisor.h)
FAULTS = {
    "no_hand": ("synthetic", "no_hand", 0.01, "no_hand"),          # doubtful on the first sample without a hand
                                                                   # (100 Hz here), released 0.1 s later
    "ft_stale": ("synthetic", "ft_silent", 0.1, "ft_stale"),       # ft_timeout
    "ft_unhealthy": ("synthetic", "ft_unhealthy", 0.05, "ft_unhealthy"),  # ft/healthy at 20 Hz
    "vision": ("synthetic", "camera_lost", 0.2 + 0.04, "vision_degraded"),  # vision_timeout + a skeleton period
    "base_fault": ("base", "estop", 0.04, "base_fault"),           # two base/healthy evaluations
    "base_remote": ("base", "rc", 0.04, "base_fault"),
    "estop": ("estop", None, 0.0, "estop"),
}
REACTION = 0.1 + 0.03  # the 100 ms budget plus one delivery hop and a period of jitter
STILL = 0.005  # [m] the simulated base's travel that counts as none (its pose is integrated at 200 Hz)
LATCH_WATCH = 2.0  # [s] how long a cleared latching fault is watched for motion before re-arming


def arrivals(collector, t0, value):
    """(arrival time, stamp, value) of the messages received since t0."""
    with collector.lock:
        return [(t, m.header.stamp.to_sec(), value(m)) for t, m in collector.items if t >= t0]


def within_rate(ramp, limit, what):
    """Each step of `ramp` ((arrival, stamp, value), in order) within `limit` per second of the time between the
    two commands, with 10 ms for the jitter. That time is the supervisor's (it integrates over the time between
    the commands it judges), which this process sees twice: as the arrivals here, which a busy machine can delay
    and then deliver back to back, and as the stamps (each command's newest sensor sample, taken before the
    supervisor ran), which a late sample shortens. A too-steep ramp exceeds both; one late delivery only one."""
    for (ta, sa, a), (tb, sb, b) in zip(ramp, ramp[1:]):
        span = max(tb - ta, sb - sa)
        assert b - a <= limit * (span + 0.01) + 1e-6, "%s: %+.4f in %.1f ms (arrivals), %.1f ms (stamps)" % (
            what, b - a, 1e3 * (tb - ta), 1e3 * (sb - sa))


class Safety(unittest.TestCase):
    def test_rule(self):
        fault = rospy.get_param("~fault")
        how, what, detect, rule = FAULTS[fault]
        safe = Collector("cmd/safe", TwistStamped)
        state = Collector("safety/state", SafetyState)
        synthetic = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        base = rospy.Publisher("sim/base_fault", String, queue_size=1, latch=True)
        pose = Collector("sim/base_pose", Pose2D)
        estop = rospy.Publisher("safety/estop", Bool, queue_size=1, latch=True)
        arm_walker(self)
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.45, 30.0), "never drove")
        if fault == "vision":
            self.assertIsNotNone(safe.wait_for(lambda m: abs(m.twist.angular.z) > 0.5, 5.0), "never turned")

        def done(m):
            if fault == "vision":
                return m.twist.angular.z == 0.0 and m.twist.linear.x <= 0.3 + 1e-9
            return m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0

        rospy.sleep(0.5)
        t0 = time.monotonic()
        if how == "synthetic":
            synthetic.publish(String(data=what))
        elif how == "base":
            base.publish(String(data=what))
        else:
            estop.publish(Bool(data=True))
        self.assertIsNotNone(safe.wait_for(done, 3.0), "%s: command never reached its safe value" % fault)
        reaction = time.monotonic() - t0
        print("%s: safe value after %.3f s (allowed %.3f)" % (fault, reaction, detect + REACTION))
        self.assertLess(reaction, detect + REACTION)
        self.assertIsNotNone(state.wait_for(lambda m: m.rule == rule, 1.0), "safety/state does not say %s" % rule)
        rospy.sleep(0.5)
        held = state.wait_for(lambda m: True, 1.0)
        self.assertEqual(held.rule, rule, "the rule did not hold")

        # recovery
        if how == "estop":
            estop.publish(Bool(data=False))  # a false on the topic does not release
            rospy.sleep(0.5)
            self.assertEqual(safe.wait_for(lambda m: True, 1.0).twist.linear.x, 0.0, "released by the topic")
            rospy.ServiceProxy("safety/release_estop", Trigger)()
        elif how == "synthetic":
            synthetic.publish(String(data="none"))
        else:
            base.publish(String(data="none"))
        latching = rule not in ("no_hand", "vision_degraded")
        if latching:
            # the fault is gone and the hand still pushes: the base moves 0 m until re-armed
            t_clear = rospy.get_time()
            rospy.sleep(LATCH_WATCH)
            with pose.lock:
                poses = [m for t, m in pose.items if t >= t_clear]
            self.assertTrue(poses, "no sim/base_pose")
            travel = math.hypot(poses[-1].x - poses[0].x, poses[-1].y - poses[0].y)
            latched = state.wait_for(lambda m: True, 1.0)
            print("%s cleared, hand still pushing: the base moved %.4f m in %.0f s; safety/state %s (%s)" % (
                fault, travel, LATCH_WATCH, latched.rule, latched.latched))
            self.assertLess(travel, STILL, "the walker moved after %s cleared, without being re-armed" % fault)
            # after a remote take-over the base itself waits in standby for an operator (base/enable_can_mode)
            self.assertEqual(latched.rule, "base_fault" if fault == "base_remote" else "disarmed")
            self.assertTrue(latched.latched.startswith(rule), latched.latched)
            with safe.lock:
                self.assertTrue(all(m.twist.linear.x == 0.0 for t, m in safe.items if t >= t_clear + 0.2))
            # a person re-arms: the hand off, a tare, the base's CAN mode after a remote, then the hand back
            arm_walker(self, enable_base=fault == "base_remote", hands_off=synthetic)
            synthetic.publish(String(data="none"))
        t1 = rospy.get_time()
        if fault == "vision":  # steering comes back, rate-limited (180 deg/s^2)
            self.assertIsNotNone(safe.wait_for(lambda m: abs(m.twist.angular.z) > 0.5, 10.0), "no steering after vision")
            # per command, against the time between two commands (within_rate: the larger of their arrivals
            # here and their stamps), with 10 ms for the jitter of two deliveries
            within_rate(arrivals(safe, t1, lambda m: abs(m.twist.angular.z)), math.radians(180.0),
                        "steering came back in a jump")
            return
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.2, 10.0), "%s: no recovery" % fault)
        ramp = arrivals(safe, t1, lambda m: m.twist.linear.x)
        moving = [r for r in ramp if r[2] > 0]
        self.assertTrue(moving and moving[0][2] <= 0.8 * 0.02 * 2 + 1e-6, "did not resume from rest: %s" % ramp[:5])
        within_rate(moving, 0.8, "resumed faster than the acceleration limit")


if __name__ == "__main__":
    rospy.init_node("test_safety")
    rostest.rosrun("fuzzy_walker", "safety", Safety, sys.argv)
