#!/usr/bin/env python3
"""A user who lets go mid-turn: at 0.5 m/s and the fuzzy law's Sharp Left (89 deg/s commanded) the hand leaves the
handle. Measured on the simulated base's true pose (sim/base_pose): how far it travels and turns from the instant
of the release until it stands still. The targets are parameters of the .test file (10 cm, 5 deg)."""
import math
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import CanFrame, SafetyState
from geometry_msgs.msg import Pose2D, TwistStamped
from std_msgs.msg import String

from walker_test_util import arm_walker, Collector


def at(samples, t):
    """The pose at time t, linearly between the two samples around it."""
    for (ta, a), (tb, b) in zip(samples, samples[1:]):
        if ta <= t <= tb:
            k = (t - ta) / (tb - ta) if tb > ta else 0.0
            dth = math.remainder(b.theta - a.theta, 2 * math.pi)
            return a.x + k * (b.x - a.x), a.y + k * (b.y - a.y), a.theta + k * dth
    raise AssertionError("no pose around t = %.3f" % t)


class LetGo(unittest.TestCase):
    def test_stops_within_the_targets(self):
        max_travel, max_heading = rospy.get_param("~max_travel"), rospy.get_param("~max_heading")
        safe = Collector("cmd/safe", TwistStamped)
        pose = Collector("sim/base_pose", Pose2D)
        state = Collector("safety/state", SafetyState)
        frames = Collector("sim/base_rx", CanFrame)
        fault = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
        arm_walker(self)
        turning = lambda m: m.twist.linear.x > 0.45 and math.degrees(m.twist.angular.z) > 80.0  # noqa: E731
        self.assertIsNotNone(safe.wait_for(turning, 40.0), "never turned left at speed")
        rospy.sleep(2.0)  # a steady turn
        with safe.lock:
            v0, w0 = safe.items[-1][1].twist.linear.x, math.degrees(safe.items[-1][1].twist.angular.z)
        t0 = rospy.get_time()
        fault.publish(String(data="no_hand"))
        wall0 = time.monotonic()
        self.assertIsNotNone(safe.wait_for(lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0, 2.0),
                             "cmd/safe never reached zero")
        t_zero = rospy.get_time() - t0
        rospy.sleep(1.5)  # the base brakes and stands
        with pose.lock:
            poses = list(pose.items)
        x0, y0, th0 = at(poses, t0)
        still = [p for t, p in poses if t >= t0 + 1.0]
        self.assertGreater(len(still), 10, "no poses after the release")
        x1, y1, th1 = still[-1].x, still[-1].y, still[-1].theta
        self.assertLess(abs(math.remainder(still[0].theta - th1, 2 * math.pi)), 1e-3, "still moving 1 s after")
        travel = math.hypot(x1 - x0, y1 - y0)
        heading = abs(math.degrees(math.remainder(th1 - th0, 2 * math.pi)))
        # the first 0x111 after the release that ends the turn, as the base received it
        with frames.lock:
            straight = [t for t, f in frames.items if t >= t0 and f.id == 0x111 and f.data[6] == 0 and f.data[7] == 0]
        with state.lock:
            rules = [m.rule for t, m in state.items if t >= t0]
        print("let go at %.2f m/s, %.1f deg/s commanded: cmd/safe zero after %.3f s, straight 0x111 after %.3f s; "
              "the base travelled %.3f m (target <= %.2f) and turned %.2f deg (target <= %.1f); rules %s" % (
                  v0, w0, t_zero, straight[0] - t0 if straight else float("nan"), travel, max_travel, heading,
                  max_heading, " -> ".join(r for i, r in enumerate(rules) if i == 0 or rules[i - 1] != r)))
        self.assertIn("contact_doubtful", rules, "the release was not seen as a doubtful contact first")
        self.assertEqual(rules[-1], "no_hand")
        self.assertLessEqual(travel, max_travel)
        self.assertLessEqual(heading, max_heading)
        self.assertLess(time.monotonic() - wall0, 10.0)


if __name__ == "__main__":
    rospy.init_node("test_let_go")
    rostest.rosrun("fuzzy_walker", "let_go", LetGo, sys.argv)
