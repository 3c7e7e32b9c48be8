#!/usr/bin/env python3
"""RangerBase's 0x111 tick follows the phase of the commands (core::SendPhase): with commands at 50 Hz on a phase
of their own, each frame carries a command about send_delay (3 ms) old, not 0-20 ms at random, and the frames keep
their 50 Hz. Medians and shares, not single frames: the machine is shared."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import TwistStamped
from fuzzy_walker.msg import CommandTiming

from walker_test_util import Collector


class SendPhase(unittest.TestCase):
    def test_frames_follow_the_commands_phase(self):
        pub = rospy.Publisher("test/cmd", TwistStamped, queue_size=5)
        timing = Collector("base/command_timing", CommandTiming)
        stop = threading.Event()

        def publish():
            # on the monotonic clock, at 50 Hz with a phase of its own (7 ms into each 20 ms of the clock)
            t = (int(time.monotonic() / 0.02) + 1) * 0.02 + 0.007
            while not stop.is_set() and not rospy.is_shutdown():
                time.sleep(max(0.0, t - time.monotonic()))
                m = TwistStamped()
                m.header.stamp = rospy.Time.now()
                m.twist.linear.x = 0.2
                pub.publish(m)
                t += 0.02
        threading.Thread(target=publish, daemon=True).start()
        try:
            rospy.sleep(3.0)  # connections, and the lock (a 20 ms phase error is pulled in within a second)
            timing.clear()
            t0 = rospy.get_time()
            rospy.sleep(6.0)
            frames = timing.since(t0)
            span = rospy.get_time() - t0
        finally:
            stop.set()
        self.assertGreater(len(frames), 0, "no base/command_timing")
        rate = len(frames) / span
        self.assertTrue(45.0 <= rate <= 55.0, "0x111 at %.1f Hz" % rate)
        ages = sorted(f.frame_age for f in frames)
        median = ages[len(ages) // 2]
        young = sum(1 for a in ages if a <= 0.010) / len(ages)
        # free-running, the median would sit anywhere in 0-20 ms, fixed by the two phases, and half the frames
        # or more would be older than 10 ms for most phases
        self.assertLess(median, 0.008, "median command age at the frame %.1f ms" % (median * 1e3))
        self.assertGreater(young, 0.8, "only %.0f %% of the frames carry a command <= 10 ms old" % (young * 100))


if __name__ == "__main__":
    rospy.init_node("test_send_phase")
    rostest.rosrun("fuzzy_walker", "send_phase", SendPhase, sys.argv)
