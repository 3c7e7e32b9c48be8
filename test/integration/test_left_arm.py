#!/usr/bin/env python3
"""A left working arm through walker.launch: the left shoulder is the one tracked (not the hanging right arm),
and the mirrored rules turn the way a left-arm user means: a right-turn intent (the left shoulder abducted to
the profile's right-turn angle, clockwise torque) turns right, down to the 0x111 frames, and a left-turn intent
turns left."""
import math
import sys
import unittest

import rospy
import rostest
import tf2_ros
from fuzzy_walker.msg import Abduction, CanFrame, Skeleton
from geometry_msgs.msg import TwistStamped, WrenchStamped

from fuzzy_walker.sim.skeleton import abduction_of, body18, in_frame, skeleton_message
from walker_test_util import arm_walker, Collector, settle, wait_for_subscriber

FRAME = "zed2i_left_camera_frame"


class LeftArm(unittest.TestCase):
    def setUp(self):
        self.tf = tf2_ros.Buffer()
        tf2_ros.TransformListener(self.tf)
        self.skel_pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=5)
        # latched: a subscriber that connects late still gets the wrench the simulated sensor is to hold
        self.wrench_pub = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=10, latch=True)
        self.angle = None
        self.timer = rospy.Timer(rospy.Duration(1.0 / 30), self.publish_skeleton)

    def publish_skeleton(self, _):
        if self.angle is None:
            return
        try:
            t = self.tf.lookup_transform(FRAME, "base_link", rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        joints = in_frame(body18(self.angle, side="left"), t.transform)
        m = skeleton_message(joints, rospy.Time.now(), FRAME)
        self.skel_pub.publish(m)

    def push(self, force, torque):
        w = WrenchStamped()  # stamp zero: on the handle now
        w.wrench.force.x, w.wrench.torque.z = force, torque
        self.assertTrue(wait_for_subscriber(self.wrench_pub), "sim_ft_sensor never subscribed to sim/ft_wrench")
        for _ in range(5):
            self.wrench_pub.publish(w)
            rospy.sleep(0.02)

    def test_left_arm_is_tracked_and_mirrored(self):
        self.assertEqual(rospy.get_param("profile/side"), "left")
        p = {k: rospy.get_param("profile/" + k) for k in ("angle_low_center", "angle_middle_center", "angle_high_center",
                                                          "torque_negative_center", "torque_neutral_center",
                                                          "torque_positive_center")}
        abduction = Collector("intent/abduction", Abduction)
        cmd = Collector("cmd/safe", TwistStamped)
        frames = Collector("sim/base_rx", CanFrame)

        # the left shoulder is tracked: its angle comes out, not the right arm's (which hangs at about 22 deg)
        self.angle = p["angle_high_center"]
        self.push(0.0, 0.0)
        a = abduction.wait_for(lambda m: m.valid and abs(m.angle_deg - self.angle) < 1.0, 40.0)
        self.assertIsNotNone(a, "the left shoulder's abduction never came out: %s" % (abduction.since(0)[-1:],))
        self.assertEqual(a.side, "left")
        self.assertGreater(abs(abduction_of(body18(self.angle, side="left"), "right") - self.angle), 5.0)
        arm_walker(self)  # nobody on the handle yet: tared and armed, as a lab does

        # a right-turn intent of a left arm: High (its right-turn angle) and the clockwise torque
        self.push(16.0, p["torque_negative_center"])
        self.assertIsNotNone(cmd.wait_for(lambda m: m.twist.linear.x > 0.3, 20.0), "never drove")
        rates = [math.degrees(m.twist.angular.z) for m in settle(cmd, 2.0)[-20:]]
        self.assertLess(sum(rates) / len(rates), -80.0, "a left arm's right-turn intent did not turn right: %s" % rates)
        steer = [f.data[6] << 8 | f.data[7] for f in frames.since(rospy.get_time() - 0.5) if f.id == 0x111]
        steer = [s - 65536 if s & 0x8000 else s for s in steer]
        self.assertTrue(steer and all(s < -600 for s in steer), "0x111 not steered right: %s" % steer[-3:])

        # and a left-turn intent (Low, counter-clockwise torque) turns left
        self.angle = p["angle_low_center"]
        self.push(16.0, p["torque_positive_center"])
        rospy.sleep(1.5)
        rates = [math.degrees(m.twist.angular.z) for m in settle(cmd, 2.0)[-20:]]
        self.assertGreater(sum(rates) / len(rates), 80.0, "a left arm's left-turn intent did not turn left: %s" % rates)


if __name__ == "__main__":
    rospy.init_node("test_left_arm")
    rostest.rosrun("fuzzy_walker", "left_arm", LeftArm, sys.argv)
