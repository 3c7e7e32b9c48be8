#!/usr/bin/env python3
"""Reads the probe's verdict: every skeleton that came back through the keypoint stage was the very object the
probe published (no copy, no serialisation)."""
import re
import sys
import unittest

import rospy
import rostest
from std_msgs.msg import String

from walker_test_util import Collector


class ZeroCopy(unittest.TestCase):
    def test_same_pointer(self):
        c = Collector("zero_copy/result", String)
        pattern = re.compile(r"sent (\d+) received (\d+) same (\d+)")
        msg = c.wait_for(lambda m: int(pattern.match(m.data).group(2)) >= 10, 30.0)
        self.assertIsNotNone(msg, "fewer than 10 skeletons came back")
        sent, received, same = (int(x) for x in pattern.match(msg.data).groups())
        self.assertEqual(same, received, msg.data)


if __name__ == "__main__":
    rospy.init_node("test_zero_copy")
    rostest.rosrun("fuzzy_walker", "zero_copy", ZeroCopy, sys.argv)
