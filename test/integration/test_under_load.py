#!/usr/bin/env python3
"""Behaviour under CPU load: with ~hogs busy-looping processes at normal priority beside the graph for ~seconds,
the commands keep their rate (the controller's 50 Hz), the steering law is never reset, the contact stays held
and no safety rule stops the walker. The hogs are this test's children, stopped by PID."""
import math
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import ControllerState, SafetyState
from geometry_msgs.msg import TwistStamped

from walker_test_util import arm_walker, Collector

HOG = "while True: pass"


class UnderLoad(unittest.TestCase):
    def test_rate_and_state_kept(self):
        hogs, seconds = rospy.get_param("~hogs"), rospy.get_param("~seconds")
        safe = Collector("cmd/safe", TwistStamped)
        ctrl = Collector("controller/state", ControllerState)
        state = Collector("safety/state", SafetyState)
        arm_walker(self)
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.45 and m.twist.angular.z > 0.3, 40.0),
                             "never turned left at speed")
        rospy.sleep(3.0)  # the admittance turn settles
        before = ctrl.wait_for(lambda m: True, 1.0)
        procs = [subprocess.Popen([sys.executable, "-c", HOG]) for _ in range(hogs)]
        try:
            t0 = rospy.get_time()
            rospy.sleep(seconds)
            t1 = rospy.get_time()
        finally:
            for p in procs:
                p.kill()
                p.wait()
        with safe.lock:
            cmds = [(t, m) for t, m in safe.items if t0 <= t <= t1]
        with ctrl.lock:
            states = [m for t, m in ctrl.items if t0 <= t <= t1]
        with state.lock:
            rules = sorted({m.rule for t, m in state.items if t0 <= t <= t1})
        rate = len(cmds) / (t1 - t0)
        gaps = [b[0] - a[0] for a, b in zip(cmds, cmds[1:])]
        resets = states[-1].resets - before.resets if states else -1
        w = [math.degrees(m.twist.angular.z) for _, m in cmds]
        print("under %d CPU hogs for %.0f s: cmd/safe %.1f Hz (nominal 50), longest gap %.0f ms, law resets %d, "
              "turn %.1f-%.1f deg/s (before %.1f), contact states %s, safety rules %s" % (
                  hogs, t1 - t0, rate, 1000 * max(gaps), resets, min(w), max(w), before.angular_z_dps,
                  sorted({m.contact for m in states}), rules))
        self.assertGreaterEqual(rate, 0.9 * 50.0)
        self.assertEqual(resets, 0, "the steering law was reset under load")
        self.assertEqual({m.contact for m in states}, {2}, "the contact was not held throughout")
        self.assertEqual(rules, ["ok"])
        # the admittance turn kept its settled value (no reset, no stall-sized dt)
        self.assertLess(max(w) - min(w), 0.1 * before.angular_z_dps + 1.0)


if __name__ == "__main__":
    rospy.init_node("test_under_load")
    rostest.rosrun("fuzzy_walker", "under_load", UnderLoad, sys.argv)
