#!/usr/bin/env python3
"""HandleStage ~handle_rate 100 on a 1 kHz stream: ft/handle comes once per 10 ms of sample stamps, as the mean of the
samples in between (a torque alternating +-1 N m about 0.5 at every sample averages to 0.5; every sample would
give 1.5 and -0.5), stamped with the newest of them; ft/wrench, once subscribed, still carries every sample."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import HandleInput
from geometry_msgs.msg import WrenchStamped

from walker_test_util import Collector


class Decimated(unittest.TestCase):
    def test_handle_at_100_hz_as_the_mean(self):
        raw = rospy.Publisher("ft/raw", WrenchStamped, queue_size=2000)
        handle = Collector("ft/handle", HandleInput)
        wrench = Collector("ft/wrench", WrenchStamped)
        t0 = rospy.Time.now().to_sec()
        sent = []

        def feed():
            # the sensor's stamps: exactly 1 ms apart, whenever the messages go out
            i, wall0 = 0, time.monotonic()
            while not rospy.is_shutdown() and i < 6000:
                while i < (time.monotonic() - wall0) * 1000.0 and i < 6000:
                    m = WrenchStamped()
                    m.header.stamp = rospy.Time.from_sec(t0 + i * 1e-3)
                    m.header.frame_id = "ft_sensor"
                    m.wrench.force.x = 15.0
                    m.wrench.torque.z = 0.5 + (1.0 if i % 2 == 0 else -1.0)
                    raw.publish(m)
                    sent.append(i)
                    i += 1
                time.sleep(0.0005)
        threading.Thread(target=feed, daemon=True).start()
        deadline = time.monotonic() + 40.0
        while len(sent) < 6000 and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.5)
        msgs = [m for _, m in handle.items]
        # the first samples wait for the tf lookups and the tare; from the second second on it is steady
        steady = [m for m in msgs if m.header.stamp.to_sec() >= t0 + 2.0]
        span = steady[-1].header.stamp.to_sec() - steady[0].header.stamp.to_sec()
        rate = (len(steady) - 1) / span
        print("ft/handle: %d messages over %.2f s of sample stamps (%.1f Hz); ft/wrench %d for %d samples"
              % (len(steady), span, rate, len(wrench.items), len(sent)))
        self.assertGreater(len(steady), 300)
        self.assertAlmostEqual(rate, 100.0, delta=2.0)
        gaps = [b.header.stamp.to_sec() - a.header.stamp.to_sec() for a, b in zip(steady, steady[1:])]
        self.assertLess(max(abs(g - 0.01) for g in gaps), 0.0015)
        # the untared torque is 0.5 +- 1 at every sample; the tare took the bias of the first samples, so the
        # torque is the mean minus that bias: the same value for every output, never the +-1 of a single sample
        torques = [m.yaw_torque for m in steady]
        self.assertLess(max(torques) - min(torques), 0.25, "not averaged: %s" % torques[:10])
        self.assertTrue(all(abs(m.push_force - steady[0].push_force) < 1e-6 for m in steady))
        # subscribed from the start: every sample (the decimated rate would be a tenth; a busy machine may drop some)
        self.assertGreater(len(wrench.items), 0.5 * len(sent))


if __name__ == "__main__":
    rospy.init_node("test_handle_stage_decimated")
    rostest.rosrun("fuzzy_walker", "handle_stage_decimated", Decimated, sys.argv)
