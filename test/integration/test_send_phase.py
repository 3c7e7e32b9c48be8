#!/usr/bin/env python3
"""RangerBase's 0x111 tick follows the phase of the commands by default (core::SendPhase): with commands at 50 Hz
on a phase of their own, each frame carries a command a few ms old (send_delay after the latest recent arrival,
at most send_delay_max), not 0-20 ms at random, and the frames keep their 50 Hz; after a pause, commands on
another phase are followed too. Medians and shares, not single frames: the machine is shared."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from fuzzy_walker.msg import CommandTiming

from walker_test_util import Collector


class SendPhase(unittest.TestCase):
    def test_frames_follow_the_commands_phase(self):
        pub = rospy.Publisher("test/cmd", TwistStamped, queue_size=5)
        timing = Collector("base/command_timing", CommandTiming)
        diagnostics = Collector("/diagnostics", DiagnosticArray)

        def segment(phase, settle, seconds):
            """Commands at 50 Hz, `phase` s into each 20 ms of the monotonic clock; the frames of the last
            `seconds` after `settle` s."""
            stop = threading.Event()

            def publish():
                t = (int(time.monotonic() / 0.02) + 1) * 0.02 + phase
                while not stop.is_set() and not rospy.is_shutdown():
                    time.sleep(max(0.0, t - time.monotonic()))
                    m = TwistStamped()
                    m.header.stamp = rospy.Time.now()
                    m.twist.linear.x = 0.2
                    pub.publish(m)
                    t += 0.02
            threading.Thread(target=publish, daemon=True).start()
            try:
                rospy.sleep(settle)
                timing.clear()
                t0 = rospy.get_time()
                rospy.sleep(seconds)
                return timing.since(t0), rospy.get_time() - t0
            finally:
                stop.set()

        # the connections and the lock (a phase error of up to 10 ms is pulled in within a second), then a pause
        # longer than the lock's 0.5 s and commands half a period later: the grid starts over on them
        first = segment(0.007, 3.0, 4.0)
        rospy.sleep(1.0)
        second = segment(0.017, 2.0, 4.0)
        for name, (frames, span) in (("first", first), ("second, 10 ms later", second)):
            self.assertGreater(len(frames), 0, "no base/command_timing")
            rate = len(frames) / span
            self.assertTrue(45.0 <= rate <= 55.0, "%s: 0x111 at %.1f Hz" % (name, rate))
            ages = sorted(f.frame_age for f in frames)
            median = ages[len(ages) // 2]
            young = sum(1 for a in ages if a <= 0.0105) / len(ages)
            # Locked, a frame goes out 2 ms after the latest recent arrival and at most 6 ms (this test's
            # ceiling) after the expected one, so the median is 2-6.5 ms in both phases. A free-running tick gives a command an age fixed by
            # the two phases, a in one and a +- 10 ms in the other: its median is over 10 ms in one of them.
            self.assertLess(median, 0.0095, "%s: median command age at the frame %.1f ms" % (name, median * 1e3))
            # Most frames young: a free-running tick leaves almost none young in one of the phases. Not nearly
            # all: a command this test's publisher sends later than the ceiling misses its frame, which then
            # carries the one before (20 ms older); on a busy host that was 20 % of the frames in one run.
            self.assertGreater(young, 0.6, "%s: only %.0f %% of the frames carry a command <= 10.5 ms old"
                               % (name, young * 100))
        # the delay in force, as the diagnostics report it: within the floor and this test's ceiling
        reported = [dict((v.key, v.value) for v in st.values) for m in diagnostics.since(0.0) for st in m.status
                    if any(v.key == "send_delay_ms" for v in st.values)]
        self.assertTrue(reported, "no send_delay_ms in ranger_base's diagnostics")
        self.assertEqual(reported[-1]["phase_locked"], "True")
        self.assertTrue(2.0 <= float(reported[-1]["send_delay_ms"]) <= 6.0, reported[-1])

    def test_an_absurd_ceiling_is_refused(self):
        # send_delay_max of half a period: the nodelet logs FATAL and starts nothing (the real base's own 500 ms
        # timeout would stop it), and the manager goes on running the other base
        rospy.sleep(2.0)
        topics = [t for t, _ in rospy.get_published_topics()]
        self.assertIn("/base/interface", topics)
        self.assertNotIn("/absurd/base/interface", topics)
        self.assertNotIn("/absurd/base/odom", topics)


if __name__ == "__main__":
    rospy.init_node("test_send_phase")
    rostest.rosrun("fuzzy_walker", "send_phase", SendPhase, sys.argv)
