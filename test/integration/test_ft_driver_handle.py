#!/usr/bin/env python3
"""The handle stage in FtDriver's receive thread: ft/handle at ~handle_rate (100 Hz) on the sensor's sample clock
with no HandleStage nodelet in the graph; the stage keeps its name (its reconfigure server and ft/tare under
handle_stage); ft/raw comes at the sensor's rate once someone subscribes; ft/receipts, once subscribed, lists exactly
the samples that closed an ft/handle message, each read after its sample time, in batches; with ~coalesce (the
default) the receive thread reads its socket a few times per ft/handle window, not once per datagram, and still
reads each window's closing sample as it arrives."""
import sys
import time
import unittest

import rosnode
import rospy
import rostest
from dynamic_reconfigure.client import Client
from fuzzy_walker.msg import HandleInput, SampleReceipts
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from std_srvs.srv import Trigger

from walker_test_util import Collector


class DriverHandle(unittest.TestCase):
    def test_handle_from_the_driver_thread(self):
        handle = Collector("ft/handle", HandleInput)
        self.assertIsNotNone(handle.wait_for(lambda m: True, 20.0), "no ft/handle from the driver")
        time.sleep(3.0)
        msgs = [m for _, m in handle.items][-200:]
        span = msgs[-1].header.stamp.to_sec() - msgs[0].header.stamp.to_sec()
        rate = (len(msgs) - 1) / span
        print("ft/handle: %.1f Hz of sample stamps" % rate)
        self.assertAlmostEqual(rate, 100.0, delta=3.0)
        self.assertTrue(all(m.header.frame_id == "ft_sensor" for m in msgs))
        self.assertNotIn("/handle_stage", rosnode.get_node_names(), "an HandleStage nodelet runs beside the driver's stage")

        # the stage under its own name: reconfigure and the host tare
        client = Client("handle_stage", timeout=10.0)
        cfg = client.update_configuration({"contact_hold_effort": 9.0})
        self.assertAlmostEqual(cfg["contact_hold_effort"], 9.0)
        rospy.wait_for_service("ft/tare", 5.0)
        self.assertTrue(rospy.ServiceProxy("ft/tare", Trigger)().success)
        handle.clear()
        time.sleep(0.5)
        after = [m for _, m in handle.items]
        self.assertGreater(len(after), 20)
        self.assertLess(abs(after[-1].push_force), 0.5, "the push is not tared away: %.2f N" % after[-1].push_force)

        # ft/receipts once subscribed: one entry per ft/handle message, with that message's stamp, 50 a batch
        receipts = Collector("ft/receipts", SampleReceipts)
        self.assertIsNotNone(receipts.wait_for(lambda m: True, 10.0), "no ft/receipts with a subscriber")
        handle.clear()
        receipts.clear()
        time.sleep(3.0)
        batches = [m for _, m in receipts.items]
        got = {}
        for b in batches:
            self.assertEqual(len(b.stamps), len(b.received))
            self.assertEqual(b.header.stamp, b.stamps[-1])
            got.update((s.to_nsec(), r) for s, r in zip(b.stamps, b.received))
        handle_stamps = [m.header.stamp.to_nsec() for _, m in handle.items]
        print("ft/receipts: %d batches, %d entries in 3 s; ft/handle %d" % (len(batches), len(got), len(handle_stamps)))
        self.assertTrue(4 <= len(batches) <= 8, "%d batches in 3 s, not one per 50 handle messages" % len(batches))
        # where both collectors overlap (the first batch began before the clear, the last one is not yet out):
        # every ft/handle stamp has its receipt, and every receipt is an ft/handle stamp
        lo, hi = max(min(got), min(handle_stamps)), min(max(got), max(handle_stamps))
        inner = set(s for s in handle_stamps if lo <= s <= hi)
        self.assertGreater(len(inner), 150)
        self.assertEqual(sorted(inner - set(got)), [], "ft/handle stamps without a receipt")
        self.assertEqual(sorted(s for s in got if lo <= s <= hi and s not in inner), [],
                         "receipts for samples that closed no ft/handle message")
        lags = sorted(r.to_sec() - s * 1e-9 for s, r in got.items())
        print("receipt after the sample time: %.6f to %.6f s, median %.6f" % (lags[0], lags[-1], lags[len(lags) // 2]))
        for lag in lags:
            self.assertTrue(-0.001 < lag < 1.0, "receipt %.6f s after its sample time" % lag)
        # the closing samples are read as they arrive, not at the end of a sleep through them (a window is 10 ms)
        self.assertLess(lags[len(lags) // 2], 0.004)
        receipts.sub.unregister()

        # ~coalesce: from the driver's diagnostics, socket reads against records over a few seconds
        diag = Collector("/diagnostics", DiagnosticArray)

        def counters(a):
            for st in a.status:
                v = {x.key: x.value for x in st.values}
                if "socket_reads" in v:
                    return int(v["records"]), int(v["socket_reads"]), int(v["coalesced_sleeps"])
            return None
        first = diag.wait_for(lambda a: counters(a) is not None, 5.0)
        self.assertIsNotNone(first, "no ft_driver diagnostics with socket_reads")
        t0 = time.time()
        last = diag.wait_for(lambda a: counters(a) is not None and time.time() - t0 > 3.0, 8.0)
        self.assertIsNotNone(last)
        (r0, n0, c0), (r1, n1, c1) = counters(first), counters(last)
        print("coalescing: %d records, %d socket reads, %d sleeps" % (r1 - r0, n1 - n0, c1 - c0))
        self.assertGreater(r1 - r0, 1000)  # diagnostics come at 1 Hz: at least two seconds of 1 kHz
        self.assertGreater(c1 - c0, 0.05 * (r1 - r0))  # about one per 10 ms window, a tenth of the records
        self.assertLess(n1 - n0, 0.6 * (r1 - r0))  # a read per datagram would be one per record here

        # ft/raw once subscribed: every record
        raw = Collector("ft/raw", WrenchStamped)
        self.assertIsNotNone(raw.wait_for(lambda m: True, 10.0), "no ft/raw with a subscriber")
        raw.clear()
        time.sleep(2.0)
        n = len(raw.items)
        print("ft/raw: %d messages in 2 s" % n)
        self.assertGreater(n, 1000)  # 2000 sent; a busy machine may drop some from this Python subscriber


if __name__ == "__main__":
    rospy.init_node("test_ft_driver_handle")
    rostest.rosrun("fuzzy_walker", "ft_driver_handle", DriverHandle, sys.argv)
