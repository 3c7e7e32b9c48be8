#!/usr/bin/env python3
"""realtime_priority:=N on walker.launch, read back from /proc: the manager's threads under SCHED_FIFO at N and
the F/T receive thread at N + 1 where this machine permits SCHED_FIFO (chrt), all at normal priority where it
does not; the F/T stream and the base run either way."""
import subprocess
import sys
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool

from walker_test_util import Collector

SCHED_OTHER, SCHED_FIFO = 0, 1


def threads(pid):
    """(tid, name, policy, rt_priority) of every thread of pid, from /proc/<pid>/task/*/stat."""
    import os
    out = []
    for tid in os.listdir("/proc/%d/task" % pid):
        with open("/proc/%d/task/%s/stat" % (pid, tid)) as f:
            stat = f.read()
        name = stat[stat.index("(") + 1:stat.rindex(")")]
        fields = stat[stat.rindex(")") + 2:].split()  # fields from 3 (state) on
        out.append((int(tid), name, int(fields[38]), int(fields[37])))  # policy is field 41, rt_priority 40
    return out


class Realtime(unittest.TestCase):
    def test_priorities(self):
        prio = rospy.get_param("~priority")
        permitted = subprocess.call(["chrt", "--fifo", "1", "true"], stderr=subprocess.DEVNULL) == 0
        healthy = Collector("ft/healthy", Bool)
        base = Collector("base/healthy", Bool)
        wrench = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=1, latch=True)
        wrench.publish(WrenchStamped())
        self.assertIsNotNone(healthy.wait_for(lambda m: m.data, 30.0), "the F/T stream never became healthy")
        self.assertIsNotNone(base.wait_for(lambda m: m.data, 30.0), "the base never became healthy")
        master = rosgraph.Master("/test_realtime")
        pid = xmlrpc.client.ServerProxy(master.lookupNode("/walker_manager")).getPid("/test_realtime")[2]
        ts = threads(pid)
        print("machine permits SCHED_FIFO: %s; walker_manager (pid %d) threads: %s" % (
            permitted, pid, ", ".join("%s %s%s" % (n, {0: "OTHER", 1: "FIFO"}.get(p, p), " %d" % r if r else "")
                                      for _, n, p, r in ts)))
        if permitted:
            self.assertTrue(all(p == SCHED_FIFO for _, _, p, _ in ts), "a manager thread is not SCHED_FIFO")
            self.assertEqual(sorted({r for _, _, _, r in ts}), [prio, prio + 1])
            self.assertEqual(sum(1 for _, _, _, r in ts if r == prio + 1), 1, "one F/T receive thread above the rest")
        else:
            self.assertTrue(all(p == SCHED_OTHER for _, _, p, _ in ts))


if __name__ == "__main__":
    rospy.init_node("test_realtime")
    rostest.rosrun("fuzzy_walker", "realtime", Realtime, sys.argv)
