#!/usr/bin/env python3
"""Only the supervisor drives the base: ranger_base executes commands from its ~commander alone. This test is the
foreign node: it publishes 0.6 m/s on cmd/safe
- while the walker stands (armed, nobody holding it): the base moves 0 m, and ranger_base's diagnostics say
  "intruder: <this node>";
- while the walker walks: the base stops (the supervisor's base_fault latches), and stays still after this node
  has gone, until re-armed; then it walks again."""
import math
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from fuzzy_walker.msg import SafetyState
from geometry_msgs.msg import Pose2D, TwistStamped
from std_msgs.msg import String

from walker_test_util import arm_walker, Collector, wait_for_subscriber

STILL = 0.005  # [m] travel that counts as none
PUBLISH_FOR = 2.0  # [s]


def travel(poses):
    return math.hypot(poses[-1].x - poses[0].x, poses[-1].y - poses[0].y) if len(poses) > 1 else 0.0


class Intruder(unittest.TestCase):
    def setUp(self):
        self.safe = Collector("cmd/safe", TwistStamped)
        self.state = Collector("safety/state", SafetyState)
        self.pose = Collector("sim/base_pose", Pose2D)
        self.diag = Collector("/diagnostics", DiagnosticArray)
        self.fault = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        self.assertTrue(wait_for_subscriber(self.fault))

    def poses_since(self, t0):
        with self.pose.lock:
            return [m for t, m in self.pose.items if t >= t0]

    def intruding(self, seconds):
        """Publishes 0.6 m/s forward on cmd/safe at 50 Hz for `seconds`, then leaves (unregisters)."""
        pub = rospy.Publisher("cmd/safe", TwistStamped, queue_size=5)
        rate = rospy.Rate(50)
        end = rospy.get_time() + seconds
        while rospy.get_time() < end and not rospy.is_shutdown():
            m = TwistStamped()
            m.header.stamp = rospy.Time.now()
            m.twist.linear.x = 0.6
            pub.publish(m)
            rate.sleep()
        pub.unregister()

    def named(self, seconds):
        """ranger_base's diagnostics naming this node as the intruder, within `seconds`."""
        me = rospy.get_name()

        def says(msg):
            return any(kv.key == "intruder" and me in kv.value for s in msg.status if "ranger_base" in s.name
                       for kv in s.values)
        return self.diag.wait_for(says, seconds)

    def test_a_foreign_publisher_never_drives_the_base(self):
        self.assertIsNotNone(self.pose.wait_for(lambda m: True, 30.0), "no sim/base_pose")
        # armed, nobody holding it: the walker stands
        arm_walker(self, hands_off=self.fault)
        t0 = rospy.get_time()
        worker = threading.Thread(target=self.intruding, args=(PUBLISH_FOR,))
        worker.start()
        self.assertIsNotNone(self.named(PUBLISH_FOR + 2.0), "ranger_base never named the intruder")
        worker.join()
        rospy.sleep(0.5)
        standing = travel(self.poses_since(t0))
        print("a foreign node on cmd/safe while the walker stands: the base moved %.4f m" % standing)
        self.assertLess(standing, STILL)

        # re-armed and walking
        rospy.sleep(1.5)  # the intruder gone for a second: ranger_base healthy again
        arm_walker(self, tare=False, hands_off=self.fault)
        self.fault.publish(String(data="none"))
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x > 0.28, 20.0), "never walked")
        rospy.sleep(1.0)
        t1 = rospy.get_time()
        worker = threading.Thread(target=self.intruding, args=(PUBLISH_FOR,))
        worker.start()
        self.assertIsNotNone(self.named(PUBLISH_FOR + 2.0), "ranger_base never named the intruder while walking")
        worker.join()
        rospy.sleep(1.0)
        poses = self.poses_since(t1)
        s = self.state.wait_for(lambda m: True, 1.0)
        walked = travel(poses)
        print("a foreign node on cmd/safe while walking: the base went %.3f m more and stopped; safety/state %s "
              "(latched %s)" % (walked, s.rule, s.latched))
        # stopped: no motion over the last half second, and the supervisor disarmed by the base's fault
        with self.pose.lock:
            last = [m for t, m in self.pose.items if t >= rospy.get_time() - 0.5]
        self.assertLess(travel(last), STILL, "the base still moves with the intruder gone")
        self.assertTrue(s.latched.startswith("base_fault"), s.latched)
        # gone: still stopped until re-armed, then walking again
        rospy.sleep(1.5)
        t2 = rospy.get_time()
        rospy.sleep(1.5)
        self.assertLess(travel(self.poses_since(t2)), STILL, "moved again without being re-armed")
        arm_walker(self, tare=False, hands_off=self.fault)
        self.fault.publish(String(data="none"))
        self.assertIsNotNone(self.safe.wait_for(lambda m: m.twist.linear.x > 0.28, 20.0), "never walked again")


if __name__ == "__main__":
    rospy.init_node("test_intruder")
    rostest.rosrun("fuzzy_walker", "intruder", Intruder, sys.argv)
