#!/usr/bin/env python3
"""Synthetic left / straight / right intent: the commanded turn rate has the expected sign and magnitude band,
and the forward speed is the admittance law's steady state for the synthetic push."""
import math
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import TwistStamped

from walker_test_util import arm_walker, Collector, settle


class Intent(unittest.TestCase):
    def test_command(self):
        lo = rospy.get_param("~min_dps")
        hi = rospy.get_param("~max_dps")
        v_expected = rospy.get_param("~linear", 0.5)
        cmd = Collector("cmd/vel", TwistStamped)
        arm_walker(self)  # the synthetic participant takes the handle once the walker is armed
        # wait until the graph drives: inputs flowing and the admittance law settled (time constant ~0.25 s)
        first = cmd.wait_for(lambda m: m.twist.linear.x > 0.1, 20.0)
        self.assertIsNotNone(first, "no forward command within 20 s")
        msgs = settle(cmd, 4.0)[-50:]  # the last second of commands
        self.assertGreater(len(msgs), 40)
        for m in msgs:
            w = math.degrees(m.twist.angular.z)
            self.assertTrue(lo <= w <= hi, "turn rate %.2f deg/s outside [%g, %g]" % (w, lo, hi))
            self.assertAlmostEqual(m.twist.linear.x, v_expected, delta=0.02)


if __name__ == "__main__":
    rospy.init_node("test_intent")
    rostest.rosrun("fuzzy_walker", "intent_" + rospy.get_param("~name", "case"), Intent, sys.argv)
