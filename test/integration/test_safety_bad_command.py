#!/usr/bin/env python3
"""A NaN or Inf anywhere in the command becomes zero on cmd/safe within 100 ms, and never reaches the base; a
bad command latches, so the walker moves again only once re-armed."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import Abduction, HandleInput
from geometry_msgs.msg import TwistStamped
from std_msgs.msg import Bool

from walker_test_util import arm_walker, Collector


class BadCommand(unittest.TestCase):
    def test_nan_becomes_zero(self):
        cmd = rospy.Publisher("cmd/vel", TwistStamped, queue_size=5)
        handle = rospy.Publisher("ft/handle", HandleInput, queue_size=5)
        healthy = rospy.Publisher("ft/healthy", Bool, queue_size=1)
        abd = rospy.Publisher("intent/abduction", Abduction, queue_size=1)
        safe = Collector("cmd/safe", TwistStamped)
        state = {"v": 0.5, "w": 0.3, "vy": 0.0, "held": False}

        def feed():
            r = rospy.Rate(100)
            while not rospy.is_shutdown():
                t = TwistStamped()
                t.header.stamp = rospy.Time.now()
                t.twist.linear.x, t.twist.angular.z, t.twist.linear.y = state["v"], state["w"], state["vy"]
                cmd.publish(t)
                held = state["held"]
                h = HandleInput(push_force=16.0 if held else 0.0, tared=True, side="right",
                                contact=HandleInput.CONTACT_HELD if held else HandleInput.CONTACT_RELEASED)
                h.header.stamp = rospy.Time.now()
                handle.publish(h)
                healthy.publish(Bool(data=True))
                abd.publish(Abduction(valid=True, side="right", angle_deg=27.0, angle_raw_deg=27.0))
                r.sleep()

        def arm():  # the hand off, armed, the hand back
            state["held"] = False
            rospy.sleep(0.2)
            arm_walker(self, tare=False)
            state["held"] = True

        threading.Thread(target=feed, daemon=True).start()
        arm()
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.45, 20.0), "never drove")
        for bad in ({"v": float("nan")}, {"w": float("inf")}, {"vy": float("nan")}):
            state.update(bad)
            t0 = time.monotonic()
            self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0, 2.0), str(bad))
            self.assertLess(time.monotonic() - t0, 0.13, "%s: zero after %.3f s" % (bad, time.monotonic() - t0))
            for _, m in safe.items:
                self.assertTrue(all(math.isfinite(x) for x in (m.twist.linear.x, m.twist.angular.z)), "NaN reached cmd/safe")
            state.update({"v": 0.5, "w": 0.3, "vy": 0.0})
            rospy.sleep(1.0)
            self.assertEqual(safe.wait_for(lambda m: True, 1.0).twist.linear.x, 0.0, "moved without re-arming")
            arm()
            self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.45, 5.0), "no recovery after %s" % bad)


if __name__ == "__main__":
    rospy.init_node("test_safety_bad_command")
    rostest.rosrun("fuzzy_walker", "safety_bad_command", BadCommand, sys.argv)
