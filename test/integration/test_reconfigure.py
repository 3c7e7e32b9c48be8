#!/usr/bin/env python3
"""Live tuning through the dynamic_reconfigure service (what dynparam and rqt_reconfigure call):
a consistent change takes effect as the rule table predicts; an inconsistent set is refused and the
previous configuration stays in force."""
import math
import sys
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from geometry_msgs.msg import TwistStamped

from walker_test_util import arm_walker, Collector, settle


class Reconfigure(unittest.TestCase):
    def turn_rate(self, cmd, seconds=1.5):
        msgs = settle(cmd, seconds)[-20:]
        self.assertGreater(len(msgs), 10)
        rates = [math.degrees(m.twist.angular.z) for m in msgs]
        return sum(rates) / len(rates)

    def test_live_thresholds(self):
        cmd = Collector("cmd/vel", TwistStamped)
        arm_walker(self)
        self.assertIsNotNone(cmd.wait_for(lambda m: m.twist.linear.x > 0.1, 20.0), "graph never drove")
        client = dynamic_reconfigure.client.Client("fuzzy_controller", timeout=10)
        # synthetic left intent: High angle and Positive torque -> Sharp Left
        self.assertGreater(self.turn_rate(cmd), 80.0)

        # the rule table: High x Positive -> Gentle Left gives the Gentle Left centre
        client.update_configuration({"rule_high_positive": 3})
        self.assertAlmostEqual(self.turn_rate(cmd), 45.0, delta=4.0)
        client.update_configuration({"rule_high_positive": 4})
        self.assertGreater(self.turn_rate(cmd), 80.0)

        # a threshold: move Positive out to 14 N m (width 2), so the 6 N m torque is 0.011 Neutral and 3e-4 Positive:
        # High x Neutral = Gentle Left dominates
        client.update_configuration({"torque_positive_center": 14.0, "torque_positive_width": 2.0})
        self.assertAlmostEqual(self.turn_rate(cmd), 45.0, delta=6.0)
        client.update_configuration({"torque_positive_center": 6.0, "torque_positive_width": 1.6667})
        self.assertGreater(self.turn_rate(cmd), 80.0)

        # inconsistent sets are refused; the answer reports the configuration in force and the output holds
        for bad in ({"angle_low_center": 30.0},  # Low above Middle (27.17)
                    {"angle_middle_width": 0.0},
                    {"torque_neutral_center": 7.0},  # Neutral above Positive
                    {"steer_sharp_left_center": 200.0}):  # outside the output universe
            answer = client.update_configuration(bad)
            for key in bad:
                self.assertNotEqual(answer[key], bad[key], "refused value %s reported as in force" % key)
            self.assertGreater(self.turn_rate(cmd), 80.0, "output changed after refused %s" % bad)
        self.assertAlmostEqual(client.get_configuration()["angle_low_center"], 20.34, places=6)

        # the live A/B switch
        client.update_configuration({"controller": "admittance"})
        # tau / k_a once the overdamped A(s) has settled (slow pole 1.17 rad/s)
        self.assertAlmostEqual(self.turn_rate(cmd, 6.0), math.degrees(6.0 / 6.0), delta=2.0)
        client.update_configuration({"controller": "fuzzy"})
        self.assertGreater(self.turn_rate(cmd), 80.0)


if __name__ == "__main__":
    rospy.init_node("test_reconfigure")
    rostest.rosrun("fuzzy_walker", "reconfigure", Reconfigure, sys.argv)
