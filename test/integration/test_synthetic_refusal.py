#!/usr/bin/env python3
"""Synthetic inputs never drive the real base. With RangerBase on SocketCAN on the master, synthetic_inputs and
sim_ft_sensor stop without publishing an input, and a simulated base announces itself and answers nothing; and a
real base that hears a synthetic source announce itself
refuses to move for good, saying why in base/healthy's reason (its diagnostics). The refusal at launch time
(demo.launch base:=can) is checked by test/python/test_launch_refusal.py."""
import sys
import time
import unittest

import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from fuzzy_walker.msg import Skeleton
from geometry_msgs.msg import Pose2D, WrenchStamped
from nodelet.srv import NodeletLoad
from std_msgs.msg import Bool, String

from walker_test_util import Collector


def alive(name):
    """The node answers its XML-RPC API (a node that has exited no longer does, even if the master lists it)."""
    return rosnode.rosnode_ping(name, max_count=1, verbose=False)


class SyntheticRefusal(unittest.TestCase):
    def test_sources_stop_and_the_real_base_refuses(self):
        wrench = Collector("ft/raw", WrenchStamped)
        skeleton = Collector("body/skeleton_raw", Skeleton)
        healthy = Collector("ft/healthy", Bool)
        interface = Collector("base/interface", String)
        sources = Collector("sim/synthetic_source", String)
        poses = Collector("sim/base_pose", Pose2D)
        self.assertIsNotNone(interface.wait_for(lambda m: m.data == "socketcan:can0", 20.0), "no base/interface")
        deadline = time.monotonic() + 20.0
        while (alive("/synthetic_inputs") or alive("/sim_ft_sensor")) and time.monotonic() < deadline:
            time.sleep(0.2)
        self.assertFalse(alive("/synthetic_inputs"), "synthetic_inputs kept running beside a real base")
        self.assertFalse(alive("/sim_ft_sensor"), "sim_ft_sensor kept running beside a real base")
        self.assertEqual(wrench.since(0), [], "a synthetic wrench was published beside a real base")
        self.assertEqual(skeleton.since(0), [], "a synthetic skeleton was published beside a real base")
        self.assertEqual(healthy.since(0), [], "a synthetic ft/healthy was published beside a real base")
        # a simulated base started on this master: silent for its ~listen_first (1 s) and then for good, once it
        # has heard base/interface; the load service returns once its onInit has
        rospy.wait_for_service("/sim_manager/load_nodelet", 20.0)
        load = rospy.ServiceProxy("/sim_manager/load_nodelet", NodeletLoad)
        self.assertTrue(load(name="/sim_base", type="fuzzy_walker/SimRangerBase", remap_source_args=[],
                             remap_target_args=[], my_argv=[], bond_id="").success, "the simulated base did not load")
        deadline = time.monotonic() + 5.0  # each source's latched announcement, in any order
        while not any(m.data == "/sim_base" for m in sources.since(0)) and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertTrue(any(m.data == "/sim_base" for m in sources.since(0)), "the simulated base did not announce itself")
        time.sleep(3.0)  # past its listen_first: still nothing, so it refused
        self.assertEqual(poses.since(0), [], "a simulated base ran beside a real base")

        # the base's side: a source that announces itself (and does not stop) makes it refuse, with the reason
        announce = rospy.Publisher("sim/synthetic_source", String, queue_size=1, latch=True)
        announce.publish(String(data="test_source"))
        diag = Collector("/diagnostics", DiagnosticArray)

        def refused(m):
            return any("ranger_base" in s.name and "synthetic input source 'test_source'" in s.message for s in m.status)
        self.assertIsNotNone(diag.wait_for(refused, 10.0), "the real base did not refuse the synthetic source")


if __name__ == "__main__":
    rospy.init_node("test_synthetic_refusal")
    rostest.rosrun("fuzzy_walker", "synthetic_refusal", SyntheticRefusal, sys.argv)
