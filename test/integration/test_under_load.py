#!/usr/bin/env python3
"""Behaviour under CPU load: with ~hogs busy-looping processes at normal priority beside the graph for ~seconds,
the commands keep their rate (the controller's 50 Hz), the steering law is never reset, the contact stays held
and no safety rule stops the walker. The hogs are this test's children, stopped by PID.

The F/T source here is synthetic_inputs, a Python process beside the graph, not the stack: a window in which
its own stamps gap past the supervisor's ft_timeout, and ft_stale rightly stops the walker, is measured again
(the hand off, armed again, the hand back), said in the output, up to WINDOWS times. A stop while the source
kept its rate is a failure."""
import math
import subprocess
import sys
import unittest

import rospy
import rostest
from fuzzy_walker.msg import ControllerState, SafetyState
from geometry_msgs.msg import TwistStamped, WrenchStamped
from std_msgs.msg import String

from walker_test_util import arm_walker, Collector

HOG = "while True: pass"
FT_TIMEOUT = 0.1  # [s] Safety.cfg's ft_timeout default
WINDOWS = 3


class UnderLoad(unittest.TestCase):
    def test_rate_and_state_kept(self):
        hogs, seconds = rospy.get_param("~hogs"), rospy.get_param("~seconds")
        safe = Collector("cmd/safe", TwistStamped)
        ctrl = Collector("controller/state", ControllerState)
        state = Collector("safety/state", SafetyState)
        raw = Collector("ft/raw", WrenchStamped)  # the synthetic source's own stamps
        fault = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        arm_walker(self)
        for window in range(1, WINDOWS + 1):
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
            with raw.lock:
                stamps = [m.header.stamp.to_sec() for t, m in raw.items if t0 <= t <= t1]
            source_gap = max([b - a for a, b in zip(stamps, stamps[1:])] or [float("inf")])
            rate = len(cmds) / (t1 - t0)
            gaps = [b[0] - a[0] for a, b in zip(cmds, cmds[1:])]
            resets = states[-1].resets - before.resets if states else -1
            w = [math.degrees(m.twist.angular.z) for _, m in cmds]
            print("under %d CPU hogs for %.0f s: cmd/safe %.1f Hz (nominal 50), longest gap %.0f ms, law resets %d, "
                  "turn %.1f-%.1f deg/s (before %.1f), contact states %s, safety rules %s, the F/T source's longest "
                  "gap %.0f ms" % (hogs, t1 - t0, rate, 1000 * max(gaps or [0.0]), resets, min(w or [0.0]),
                                   max(w or [0.0]), before.angular_z_dps, sorted({m.contact for m in states}), rules,
                                   1000 * source_gap))
            if "ft_stale" in rules and source_gap > FT_TIMEOUT and window < WINDOWS:
                print("window %d: the synthetic F/T source itself stalled %.0f ms (its own stamps), past ft_timeout, "
                      "and ft_stale stopped the walker as it must; armed again, measuring again" % (
                          window, 1000 * source_gap))
                arm_walker(self, hands_off=fault)
                fault.publish(String(data="none"))  # the hand takes the handle again
                continue
            self.assertGreaterEqual(rate, 0.9 * 50.0)
            self.assertEqual(resets, 0, "the steering law was reset under load")
            self.assertEqual({m.contact for m in states}, {2}, "the contact was not held throughout")
            self.assertEqual(rules, ["ok"])
            # the admittance turn kept its settled value (no reset, no stall-sized dt)
            self.assertLess(max(w) - min(w), 0.1 * before.angular_z_dps + 1.0)
            return

if __name__ == "__main__":
    rospy.init_node("test_under_load")
    rostest.rosrun("fuzzy_walker", "under_load", UnderLoad, sys.argv)
