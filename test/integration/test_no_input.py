#!/usr/bin/env python3
"""With no F/T and no skeleton input, the graph commands nothing but zero, at its full rate."""
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import TwistStamped

from walker_test_util import Collector, settle


class NoInput(unittest.TestCase):
    def test_only_zero(self):
        for topic in ("cmd/vel", "cmd/admittance"):
            c = Collector(topic, TwistStamped)
            self.assertIsNotNone(c.wait_for(lambda m: True, 20.0), "%s never published" % topic)
            msgs = settle(c, 3.0)
            self.assertGreater(len(msgs), 100, "%s: only %d commands in 3 s" % (topic, len(msgs)))
            for m in msgs:
                t = m.twist
                self.assertEqual((t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z),
                                 (0.0,) * 6, topic)


if __name__ == "__main__":
    rospy.init_node("test_no_input")
    rostest.rosrun("fuzzy_walker", "no_input", NoInput, sys.argv)
