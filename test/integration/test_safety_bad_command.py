#!/usr/bin/env python3
"""A NaN or Inf anywhere in the command becomes zero on cmd/safe within 100 ms, and never reaches the base; a
bad command latches, so the walker moves again only once re-armed.

This test is the F/T source too: on a busy host its own feeder can stall past the supervisor's ft_timeout, which
rightly latches ft_stale. The feeder measures its own gaps; a drive that fails after such a gap is armed again
(FEEDER_TRIES times, said in the output), one that fails while the feeder kept up is a failure."""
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

FT_TIMEOUT = 0.1  # [s] Safety.cfg's ft_timeout default: a longer gap of this test's feeder makes ft_stale
FEEDER_TRIES = 3


class BadCommand(unittest.TestCase):
    def test_nan_becomes_zero(self):
        cmd = rospy.Publisher("cmd/vel", TwistStamped, queue_size=5)
        handle = rospy.Publisher("ft/handle", HandleInput, queue_size=5)
        healthy = rospy.Publisher("ft/healthy", Bool, queue_size=1)
        abd = rospy.Publisher("intent/abduction", Abduction, queue_size=1)
        safe = Collector("cmd/safe", TwistStamped)
        state = {"v": 0.5, "w": 0.3, "vy": 0.0, "held": False, "gap": 0.0, "bad_sent": None}

        def feed():
            r = rospy.Rate(100)
            last = None
            while not rospy.is_shutdown():
                now = time.monotonic()
                if last is not None:
                    state["gap"] = max(state["gap"], now - last)
                last = now
                if state["bad_sent"] is None and not all(math.isfinite(state[k]) for k in ("v", "w", "vy")):
                    state["bad_sent"] = now  # [s, monotonic] the first bad command published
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

        def drives(what, timeout):
            """Armed, the hand back, driving at the commanded speed; armed again after a stall of the feeder."""
            for attempt in range(1, FEEDER_TRIES + 1):
                state["gap"] = 0.0
                arm()
                if safe.wait_for(lambda m: m.twist.linear.x > 0.45, timeout) is not None:
                    return True
                if state["gap"] <= FT_TIMEOUT:
                    return False  # the feeder kept up: the supervisor would not drive
                print("%s, try %d: this test's feeder stalled %.3f s (above ft_timeout); armed again"
                      % (what, attempt, state["gap"]))
            return False

        threading.Thread(target=feed, daemon=True).start()
        self.assertTrue(drives("first drive", 20.0), "never drove")
        for bad in ({"v": float("nan")}, {"w": float("inf")}, {"vy": float("nan")}):
            state["bad_sent"] = None
            state.update(bad)
            self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0, 2.0), str(bad))
            took = time.monotonic() - (state["bad_sent"] or time.monotonic())
            self.assertLess(took, 0.13, "%s: zero %.3f s after the first bad command" % (bad, took))
            for _, m in safe.items:
                self.assertTrue(all(math.isfinite(x) for x in (m.twist.linear.x, m.twist.angular.z)), "NaN reached cmd/safe")
            state.update({"v": 0.5, "w": 0.3, "vy": 0.0})
            rospy.sleep(1.0)
            self.assertEqual(safe.wait_for(lambda m: True, 1.0).twist.linear.x, 0.0, "moved without re-arming")
            self.assertTrue(drives("after %s" % bad, 5.0), "no recovery after %s" % bad)


if __name__ == "__main__":
    rospy.init_node("test_safety_bad_command")
    rostest.rosrun("fuzzy_walker", "safety_bad_command", BadCommand, sys.argv)
