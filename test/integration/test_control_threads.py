#!/usr/bin/env python3
"""The control path on threads of its own (callback_thread.h), read back from /proc while walker.launch runs:
- walker_manager has one control thread, fw_control, shared by the controllers, the supervisor and the base's
  command input (~control_thread), and no thread of their own for any of them;
- it wakes for the control callbacks (ft/handle at 100 Hz, the 50 Hz ticks), far more often than the 10 times a
  second an idle one wakes for its wait's timeout;
- the base's send tick keeps a thread of its own, fw_base_send, busy at 50 Hz with nothing else on it: its
  command timeout is what stops the base if the shared thread hangs (doc/safety.md).
A control callback back on the nodelet's queue would leave fw_control idle, a nodelet that ignored
~control_thread would start a thread of its own, and a send tick moved onto fw_control would leave fw_base_send
idle: each fails here."""
import os
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from std_msgs.msg import Bool

from walker_test_util import Collector

ACTIVE = ("fw_control", "fw_base_send")
OWN = ("fw_fuzzy_contro", "fw_admittance_c", "fw_supervisor")  # their threads with an empty ~control_thread
BUSY_PER_S = 25.0  # wake-ups a second; an idle CallbackThread makes about 10


def thread_switches(pid):
    """{thread name: voluntary context switches} of pid's threads (one thread per name here)."""
    out = {}
    for tid in os.listdir("/proc/%d/task" % pid):
        try:
            with open("/proc/%d/task/%s/comm" % (pid, tid)) as f:
                name = f.read().strip()
            with open("/proc/%d/task/%s/status" % (pid, tid)) as f:
                n = next(int(line.split()[1]) for line in f if line.startswith("voluntary_ctxt_switches"))
        except (FileNotFoundError, ProcessLookupError):
            continue  # a thread that ended meanwhile
        out.setdefault(name, 0)
        out[name] += n
    return out


class ControlThreads(unittest.TestCase):
    def test_the_control_path_shares_one_thread_and_the_send_tick_keeps_its_own(self):
        ft = Collector("ft/healthy", Bool)
        base = Collector("base/healthy", Bool)
        self.assertIsNotNone(ft.wait_for(lambda m: m.data, 30.0), "the F/T stream never became healthy")
        self.assertIsNotNone(base.wait_for(lambda m: m.data, 30.0), "the base never became healthy")
        master = rosgraph.Master("/test_control_threads")
        pid = xmlrpc.client.ServerProxy(master.lookupNode("/walker_manager")).getPid("/test_control_threads")[2]
        a = thread_switches(pid)
        t0 = time.monotonic()
        time.sleep(4.0)
        b = thread_switches(pid)
        span = time.monotonic() - t0
        rates = {n: (b.get(n, 0) - a.get(n, 0)) / span for n in b if n.startswith("fw_")}
        print("walker_manager (pid %d) control threads, wake-ups a second: %s" % (
            pid, ", ".join("%s %.0f" % kv for kv in sorted(rates.items()))))
        for name in ACTIVE:
            self.assertIn(name, b, "no %s thread in walker_manager: %s" % (name, sorted(b)))
            self.assertGreater(rates[name], BUSY_PER_S, "%s does not run the control callbacks" % name)
        for name in OWN:
            self.assertNotIn(name, b, "a thread of its own beside the shared fw_control: %s" % sorted(b))


if __name__ == "__main__":
    rospy.init_node("test_control_threads")
    rostest.rosrun("fuzzy_walker", "control_threads", ControlThreads, sys.argv)
