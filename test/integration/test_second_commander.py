#!/usr/bin/env python3
"""A second commander on cmd/vel: this test publishes on it beside the fuzzy controller. The supervisor must stop
(bad_command, cmd/safe zero) as soon as the second publisher connects, before it has sent anything that could
move the walker, name both publishers in safety/state, and drive again (from rest) once it is gone."""
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import SafetyState
from geometry_msgs.msg import TwistStamped
from std_msgs.msg import String

from walker_test_util import arm_walker, Collector

DRIVING = lambda m: m.twist.linear.x > 0.45  # noqa: E731
STOPPED = lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0  # noqa: E731


class SecondCommander(unittest.TestCase):
    def test_stops_and_names_the_publishers(self):
        safe = Collector("cmd/safe", TwistStamped)
        state = Collector("safety/state", SafetyState)
        fault = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        arm_walker(self)
        self.assertIsNotNone(safe.wait_for(DRIVING, 40.0), "never drove")
        t0 = time.monotonic()
        rogue = rospy.Publisher("cmd/vel", TwistStamped, queue_size=1)  # connected, silent
        self.assertIsNotNone(safe.wait_for(STOPPED, 3.0), "a second publisher did not stop the walker")
        print("second publisher connected: cmd/safe zero after %.3f s" % (time.monotonic() - t0))
        # now it sends, fast and forward: nothing of it may reach the base
        t_send = rospy.get_time()
        for _ in range(50):
            m = TwistStamped()
            m.header.stamp = rospy.Time.now()
            m.twist.linear.x = 0.6
            rogue.publish(m)
            rospy.sleep(0.01)
        me = rospy.get_name()  # rostest names this node after the test
        bad = state.wait_for(lambda m: m.rule == "bad_command" and me in m.reason, 2.0)
        self.assertIsNotNone(bad, "safety/state does not name the second commander")
        print("safety/state: %s: %s" % (bad.rule, bad.reason))
        self.assertIn("/walker_manager", bad.reason)
        with safe.lock:
            moving = [m.twist.linear.x for t, m in safe.items if t >= t_send and not STOPPED(m)]
        self.assertEqual(moving, [], "a command reached cmd/safe while two commanders published")
        rogue.unregister()
        # a second commander latches: with one commander left the walker stays still until a person re-arms it
        t_gone = rospy.get_time()
        rospy.sleep(2.0)
        with safe.lock:
            moving = [m.twist.linear.x for t, m in safe.items if t >= t_gone and not STOPPED(m)]
        self.assertEqual(moving, [], "the walker moved again without being re-armed")
        held = state.wait_for(lambda m: True, 1.0)
        self.assertEqual(held.rule, "disarmed")
        self.assertTrue(held.latched.startswith("bad_command"), held.latched)
        arm_walker(self, tare=False, hands_off=fault)
        fault.publish(String(data="none"))
        self.assertIsNotNone(safe.wait_for(DRIVING, 15.0), "did not drive again once re-armed")


if __name__ == "__main__":
    rospy.init_node("test_second_commander")
    rostest.rosrun("fuzzy_walker", "second_commander", SecondCommander, sys.argv)
