#!/usr/bin/env python3
"""The safety limits can be changed live only within the ceiling fixed at launch: a set within it is taken, one
past it is refused whole (the configuration in force reported back) and changes nothing on cmd/safe; a key the
ceiling file leaves out is capped at its launch value; a floor (deadman_force) holds from below."""
import sys
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
import yaml
from geometry_msgs.msg import TwistStamped

from walker_test_util import arm_walker, Collector


class Ceiling(unittest.TestCase):
    def test_within_and_past_the_ceiling(self):
        import rospkg
        ceiling = yaml.safe_load(open(rospkg.RosPack().get_path("fuzzy_walker") + "/config/safety/ceiling_example.yaml"))
        safe = Collector("cmd/safe", TwistStamped)
        arm_walker(self)
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x > 0.45, 40.0), "never drove")
        client = dynamic_reconfigure.client.Client("safety_supervisor", timeout=30)
        launch = client.get_configuration(timeout=10)

        def update(**kv):
            return client.update_configuration(kv)

        self.assertLess(launch["max_linear"], ceiling["max_linear"])
        got = update(max_linear=ceiling["max_linear"])  # up to the ceiling: taken
        self.assertAlmostEqual(got["max_linear"], ceiling["max_linear"])
        got = update(max_linear=ceiling["max_linear"] + 0.1)  # past it: refused, the one in force reported
        self.assertAlmostEqual(got["max_linear"], ceiling["max_linear"])
        got = update(linear_jerk=launch["linear_jerk"] + 1.0)  # not in the file: capped at its launch value
        self.assertAlmostEqual(got["linear_jerk"], launch["linear_jerk"])
        got = update(deadman_force=ceiling["deadman_force"] - 1.0)  # a floor
        self.assertAlmostEqual(got["deadman_force"], ceiling["deadman_force"])
        got = update(max_linear=0.3, linear_jerk=launch["linear_jerk"] - 1.0)  # tighter is always fine
        self.assertAlmostEqual(got["max_linear"], 0.3)
        self.assertIsNotNone(safe.wait_for(lambda m: abs(m.twist.linear.x - 0.3) < 1e-6, 5.0), "0.3 m/s not in force")
        # a refused set changes nothing at all, not even the keys within the ceiling
        got = update(max_linear=0.5, max_angular_dps=ceiling["max_angular_dps"], linear_accel=ceiling["linear_accel"] + 1)
        self.assertAlmostEqual(got["max_linear"], 0.3)
        rospy.sleep(1.0)
        self.assertAlmostEqual(safe.wait_for(lambda m: True, 1.0).twist.linear.x, 0.3)
        client.close()


if __name__ == "__main__":
    rospy.init_node("test_ceiling")
    rostest.rosrun("fuzzy_walker", "ceiling", Ceiling, sys.argv)
