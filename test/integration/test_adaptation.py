#!/usr/bin/env python3
"""The online adaptation through the ROS API: off by default; switched on live it moves the abduction terms
towards the straight posture (here the posture sits 1.5 deg above retuned abduction terms, as after a drift),
so the slow left turn that offset causes fades; controller/state and the rviz text show it; reset_adaptation
puts the calibrated terms back, and switching it off does too."""
import math
import sys
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from fuzzy_walker.msg import ControllerState
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from walker_test_util import arm_walker, Collector, settle

POSTURE = 27.17  # [deg] the synthetic straight posture: user 5's calibrated Middle centre
SHIFT = 1.5      # [deg] the posture above the retuned terms
CENTRES = {"angle_low_center": 20.34, "angle_middle_center": POSTURE, "angle_high_center": 39.06}  # user 5


def mean_turn(states):
    return sum(m.angular_z_dps for m in states) / len(states)


class Adaptation(unittest.TestCase):
    def test_live_adaptation(self):
        state = Collector("controller/state", ControllerState)
        viz = Collector("viz/markers", MarkerArray)
        arm_walker(self)
        self.assertIsNotNone(state.wait_for(lambda m: m.linear_x > 0.3, 30.0), "the demo never walked")
        client = dynamic_reconfigure.client.Client("fuzzy_controller", timeout=10)
        self.assertFalse(client.get_configuration()["adapt_middle"], "the adaptation must be off by default")
        last = settle(state, 1.0)
        self.assertFalse(any(m.adaptation for m in last))
        self.assertTrue(all(m.middle_offset_deg == 0.0 and abs(m.middle_centre_deg - POSTURE) < 1e-6 for m in last))

        # a drifted posture (all three terms SHIFT below it): the calibrated law turns left slowly
        client.update_configuration({k: v - SHIFT for k, v in CENTRES.items()})
        drifted = mean_turn(settle(state, 2.0)[-25:])
        self.assertGreater(drifted, 1.5, "the 1.5 deg offset should turn the calibrated law")

        client.update_configuration({"adapt_middle": True, "adapt_time_constant": 3.0})
        learnt = state.wait_for(lambda m: m.adaptation and m.middle_offset_deg > 0.9 * SHIFT, 30.0)
        self.assertIsNotNone(learnt, "the adaptation did not follow the posture")
        self.assertLessEqual(learnt.middle_offset_deg, SHIFT + 0.3)
        self.assertAlmostEqual(learnt.middle_centre_deg, POSTURE - SHIFT + learnt.middle_offset_deg, delta=0.05)
        self.assertTrue(any(m.adapting for m in state.since(rospy.get_time() - 5.0)))
        adapted = mean_turn(settle(state, 2.0)[-25:])
        print("posture %.1f deg above the abduction terms: turn %.2f deg/s calibrated, %.2f deg/s adapted "
              "(offset %.2f deg)" % (SHIFT, drifted, adapted, learnt.middle_offset_deg))
        self.assertLess(abs(adapted), 0.3 * drifted)
        texts = [mk.text for _, arr in viz.items[-10:] for mk in arr.markers if mk.ns == "controller_state"]
        self.assertTrue(any("adaptation: Middle" in t for t in texts), "rviz text does not show the adaptation")

        # an explicit reset: the calibrated terms back at once
        reset = rospy.ServiceProxy("fuzzy_controller/reset_adaptation", Trigger)
        reset.wait_for_service(5.0)
        t0 = rospy.get_time()
        answer = reset()
        self.assertTrue(answer.success)
        self.assertIn("back to the calibration", answer.message)
        after = state.wait_for(lambda m: m.header.stamp.to_sec() >= 0 and m.middle_offset_deg < 0.5 * SHIFT, 2.0)
        self.assertIsNotNone(after, "reset_adaptation did not put the terms back")
        self.assertLess(rospy.get_time() - t0, 2.0)

        # off: the calibration exactly, and the calibrated law's turn again
        client.update_configuration({"adapt_middle": False})
        off = settle(state, 2.0)[-25:]
        self.assertTrue(all(not m.adaptation and m.middle_offset_deg == 0.0 for m in off))
        self.assertAlmostEqual(mean_turn(off), drifted, delta=0.3 * drifted)
        client.update_configuration(CENTRES)


if __name__ == "__main__":
    rospy.init_node("test_adaptation")
    rostest.rosrun("fuzzy_walker", "adaptation", Adaptation, sys.argv)
