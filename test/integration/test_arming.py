#!/usr/bin/env python3
"""Nothing moves until a person arms the walker, and a fall onto the handle stops it for good (until re-armed),
measured on the simulated base's true pose (sim/base_pose at 200 Hz) in the demo graph:
- launched with a hand on the handle from the start (an engineer measuring the mounts, a preload): for
  UNARMED_WATCH the base does not move and safety/state says disarmed, and why;
- arming with the hand on the handle is refused and names the handle and the missing tare; a tare with the hand
  on the handle is refused and says it saw a load;
- hands off: the tare and the arming are accepted; the participant grips and the walker walks;
- safety/disarm stops it through the fault deceleration, and it stays still;
- re-armed and walking, the participant falls onto the handle (the load to 600 N within 0.15 s): the walker brakes
  to zero through the fault deceleration, the rule is overload, and it stays still until re-armed."""
import math
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import SafetyState
from geometry_msgs.msg import Pose2D, TwistStamped
from std_msgs.msg import String

from fuzzy_walker.arm import call
from walker_test_util import arm_walker, Collector, wait_for_subscriber

UNARMED_WATCH = 5.0  # [s] held from launch, unarmed
STILL = 0.005        # [m] travel that counts as none
FAULT_DECEL = 8.0    # [m/s^2] Safety.cfg fault_linear_decel
JITTER = 0.05        # [s] two deliveries and a period of this shared machine


def travel(poses):
    return math.hypot(poses[-1].x - poses[0].x, poses[-1].y - poses[0].y) if len(poses) > 1 else 0.0


class Arming(unittest.TestCase):
    def setUp(self):
        self.safe = Collector("cmd/safe", TwistStamped)
        self.state = Collector("safety/state", SafetyState)
        self.pose = Collector("sim/base_pose", Pose2D)
        self.fault = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        self.assertTrue(wait_for_subscriber(self.fault))

    def poses_since(self, t0):
        with self.pose.lock:
            return [m for t, m in self.pose.items if t >= t0]

    def test_disarmed_until_armed_and_a_fall_latches(self):
        # held from launch: the synthetic hand pushes and leans before anyone armed anything
        self.fault.publish(String(data="hold"))
        self.assertIsNotNone(self.pose.wait_for(lambda m: True, 30.0), "no sim/base_pose")
        t0 = rospy.get_time()
        rospy.sleep(UNARMED_WATCH)
        moved = travel(self.poses_since(t0))
        with self.safe.lock:
            commanded = [m.twist.linear.x for t, m in self.safe.items if t >= t0]
        s = self.state.wait_for(lambda m: True, 1.0)
        print("held from launch, not armed: the base moved %.4f m in %.0f s; safety/state %s (%s)" % (
            moved, UNARMED_WATCH, s.rule, s.reason))
        self.assertLess(moved, STILL)
        self.assertTrue(commanded and all(v == 0.0 for v in commanded), "a command reached the base unarmed")
        self.assertEqual(s.rule, "disarmed")
        self.assertFalse(s.armed)
        self.assertIn("safety/arm", s.reason)

        # arming and taring with the hand on the handle: refused, and they say why
        ok, msg = call("safety/arm", 5.0)
        self.assertFalse(ok)
        self.assertIn("handle_released", msg)
        self.assertIn("tared", msg)
        ok, msg = call("ft/tare", 5.0)
        self.assertFalse(ok)
        self.assertIn("a load on the handle", msg)
        print("armed with a hand on the handle: %s\ntared with it: %s" % (call("safety/arm", 5.0)[1], msg))

        # hands off: tared and armed; the participant grips and walks
        arm_walker(self, hands_off=self.fault)
        self.fault.publish(String(data="none"))
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x > 0.25, 20.0), "never walked once armed")
        self.assertTrue(self.state.wait_for(lambda m: m.armed, 1.0).armed)

        # safety/disarm: stops, and it stays still
        self.assertTrue(call("safety/disarm", 5.0)[0])
        t_off = rospy.get_time()
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x == 0.0, 1.0), "safety/disarm did not stop")
        rospy.sleep(1.5)
        with self.safe.lock:
            self.assertTrue(all(m.twist.linear.x == 0.0 for t, m in self.safe.items if t >= t_off + 0.3))
        self.assertEqual(self.state.wait_for(lambda m: True, 1.0).rule, "disarmed")

        # re-armed, walking: the participant falls onto the handle
        arm_walker(self, tare=False, hands_off=self.fault)
        self.fault.publish(String(data="none"))
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x > 0.28, 20.0), "never walked re-armed")
        rospy.sleep(1.0)
        with self.safe.lock:
            v0 = self.safe.items[-1][1].twist.linear.x
        t_fall, wall0 = rospy.get_time(), time.monotonic()
        self.fault.publish(String(data="fall"))
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x == 0.0, 2.0), "the fall did not stop it")
        stopped_after = time.monotonic() - wall0
        rospy.sleep(1.5)
        s = self.state.wait_for(lambda m: True, 1.0)
        with self.state.lock:
            rules = [m.rule for t, m in self.state.items if t >= t_fall]
        moved = travel(self.poses_since(t_fall))
        print("fall onto the handle at %.2f m/s: cmd/safe zero after %.3f s, the base travelled %.3f m; rules %s; "
              "latched: %s" % (v0, stopped_after, moved, " -> ".join(r for i, r in enumerate(rules)
                                                                        if i == 0 or rules[i - 1] != r), s.latched))
        self.assertIn("overload", rules)
        self.assertTrue(s.latched.startswith("overload"), s.latched)
        # the load reaches max_load (250 N) within 0.15 s of the fall, or its rise trips first; then the fault
        # deceleration
        self.assertLess(stopped_after, 0.15 + v0 / FAULT_DECEL + 0.1 + JITTER)
        # still stopped with the body on the handle, and after it got up (the load gone, the hand back)
        self.fault.publish(String(data="none"))
        t_up = rospy.get_time()
        rospy.sleep(2.0)
        self.assertLess(travel(self.poses_since(t_up)), STILL, "moved after the fall without being re-armed")


if __name__ == "__main__":
    rospy.init_node("test_arming")
    rostest.rosrun("fuzzy_walker", "arming", Arming, sys.argv)
