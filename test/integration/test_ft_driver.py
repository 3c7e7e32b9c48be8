#!/usr/bin/env python3
"""FtDriver against the simulated sensor: streaming and scaling, the rate, tare, and every injected fault
with its documented reaction (ft/healthy false within the 100 ms timeout, counters, nothing malformed published).
~tare_mode says which tare the driver under test was launched with: software (0x0042 to the sensor) or host."""
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger

from walker_test_util import Collector, settle

EXPECTED = (10.0, -5.0, 20.0, 1.0, -0.5, 2.0)


def values(m):
    f, t = m.wrench.force, m.wrench.torque
    return (f.x, f.y, f.z, t.x, t.y, t.z)


class FtDriver(unittest.TestCase):
    def setUp(self):
        self.raw = Collector("ft/raw", WrenchStamped)
        self.healthy = Collector("ft/healthy", Bool)
        self.diag = Collector("/diagnostics", DiagnosticArray)
        self.fault = rospy.Publisher("sim/ft_fault", String, queue_size=1, latch=True)

    def counters(self):
        d = self.diag.wait_for(lambda a: any(s.name.endswith("ft_sensor") for s in a.status), 5.0)
        self.assertIsNotNone(d, "no ft_sensor diagnostics")
        s = [s for s in d.status if s.name.endswith("ft_sensor")][0]
        return {v.key: v.value for v in s.values}

    def inject(self, fault):
        self.fault.publish(String(data=fault))

    def time_until_unhealthy(self, fault):
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 5.0), "not healthy before %s" % fault)
        t0 = time.monotonic()
        self.inject(fault)
        m = self.healthy.wait_for(lambda m: not m.data, 2.0)
        self.assertIsNotNone(m, "%s: ft/healthy never went false" % fault)
        return time.monotonic() - t0

    def test_streaming_tare_and_faults(self):
        first = self.raw.wait_for(lambda m: True, 20.0)
        self.assertIsNotNone(first, "no wrench within 20 s")
        msgs = settle(self.raw, 2.0)
        for m in msgs[-20:]:
            for got, want in zip(values(m), EXPECTED):
                self.assertAlmostEqual(got, want, places=5)
        stamps = [m.header.stamp.to_sec() for m in msgs]
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), "stamps not increasing")
        # the rate from the records' own stamps (the sensor's sample clock): a stall of this busy machine
        # delays and then bunches the deliveries, but does not change how many records a second the sensor sent
        self.assertGreater(len(msgs), 1000, "%d records in 2 s at 1 kHz" % len(msgs))
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        self.assertTrue(900 <= rate <= 1100, "%.0f records/s at 1 kHz" % rate)

        tare = rospy.ServiceProxy("ft/sensor_tare", Trigger)
        tare.wait_for_service(5.0)
        res = tare()
        self.assertTrue(res.success, res.message)
        mode = rospy.get_param("~tare_mode")
        if mode == "software":  # the sensor biases itself
            self.assertIn("0x0042", res.message)
        elif mode == "host":  # the driver subtracts the mean of its latest samples
            self.assertIn("host bias set from", res.message)
        else:
            self.fail("~tare_mode must be software or host (got %r)" % mode)
        rospy.sleep(0.3)
        for m in settle(self.raw, 0.2)[-20:]:
            for got in values(m):
                self.assertAlmostEqual(got, 0.0, places=4)

        # silence: healthy false within the 100 ms timeout (plus the 5 ms check period and delivery)
        latency = self.time_until_unhealthy("silence")
        self.assertLess(latency, 0.15, "silence detected after %.3f s" % latency)
        self.inject("none")
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 3.0), "no recovery after silence")

        # a status error bit: unhealthy at once, and the suspect data is not published
        latency = self.time_until_unhealthy("status:0x80000004")
        self.assertLess(latency, 0.1)
        rospy.sleep(0.1)
        self.assertEqual(len(settle(self.raw, 0.3)), 0, "records with an error status were published")
        self.inject("none")
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 3.0))

        # the stream restarts from sequence 1 (power cycle): the driver must follow it, not drop it as late
        self.inject("restart")
        rospy.sleep(0.3)
        got = settle(self.raw, 0.5)
        self.assertGreater(len(got), 400, "after a stream restart only %d records in 0.5 s" % len(got))
        deadline = time.monotonic() + 3.0
        while int(self.counters()["stream_restarts"]) < 1 and time.monotonic() < deadline:
            rospy.sleep(0.3)
        self.assertGreaterEqual(int(self.counters()["stream_restarts"]), 1)

        before = self.counters()
        for fault in ("loss:0.2", "duplicate", "reorder"):
            self.inject(fault)
            rospy.sleep(0.5)
        for fault in ("truncated", "oversized", "garbage"):
            self.inject(fault)
            got = settle(self.raw, 0.5)
            self.assertLessEqual(len(got), 60, "%s: %d messages published from malformed packets" % (fault, len(got)))
        self.inject("none")
        self.assertIsNotNone(self.raw.wait_for(lambda m: True, 3.0), "driver did not survive malformed packets")
        rospy.sleep(1.5)
        after = self.counters()
        for key in ("lost", "duplicates", "out_of_order", "malformed_packets"):
            self.assertGreater(int(after[key]), int(before[key]), key)


if __name__ == "__main__":
    rospy.init_node("test_ft_driver")
    rostest.rosrun("fuzzy_walker", "ft_driver", FtDriver, sys.argv)
