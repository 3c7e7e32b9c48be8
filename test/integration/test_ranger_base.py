#!/usr/bin/env python3
"""RangerBase over the in-process CAN wire (ranger_base_inproc.test), or over the unix wire to the simulated base in
another process (ranger_base_unix.test), against the simulated base: it drives, stops on its own command
timeout, reports health, re-enables CAN mode after the base falls to standby, and never forwards NaN; the
driver's wheel angle in 0x111 is the Double-Ackermann one for the commanded radius, and the simulated base's path
has the radius that angle gives; a simulated base with an absurd ~listen_first starts nothing."""
import math
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Pose2D, TwistStamped
from nav_msgs.msg import Odometry
from nodelet.srv import NodeletList
from fuzzy_walker.msg import CanFrame
from std_msgs.msg import Bool, String

from walker_test_util import Collector


WINDOW_TRIES = 3  # a measuring window lost to this test's own stall is tried again, this often


class RangerBase(unittest.TestCase):
    def setUp(self):
        self.cmd_pub = rospy.Publisher("test/cmd", TwistStamped, queue_size=5)
        self.fault_pub = rospy.Publisher("sim/base_fault", String, queue_size=1, latch=True)
        self.odom = Collector("base/odom", Odometry)
        self.healthy = Collector("base/healthy", Bool)
        self.diag = Collector("/diagnostics", DiagnosticArray)
        self.command = None
        self.stop = False
        threading.Thread(target=self._publish, daemon=True).start()

    def _publish(self):
        rate = rospy.Rate(50)  # the control rate: 80 ms of slack before the driver's 100 ms timeout
        while not rospy.is_shutdown() and not self.stop:
            if self.command is not None:
                m = TwistStamped()
                m.header.stamp = rospy.Time.now()
                m.twist.linear.x, m.twist.angular.z = self.command
                self.cmd_pub.publish(m)
            rate.sleep()

    def speed(self):
        return self.odom.wait_for(lambda m: True, 5.0).twist.twist.linear.x

    def test_base_interface_names_the_link(self):
        """base/interface says which link ranger_base drives: never "socketcan", which the synthetic sources'
        guard takes for a real base."""
        link = rospy.get_param("~link", "inproc:ranger")
        interface = Collector("base/interface", String)
        self.assertIsNotNone(interface.wait_for(lambda m: m.data == link, 10.0), "base/interface is not %s" % link)

    def test_an_absurd_listen_first_is_refused(self):
        """A simulated base with ~listen_first beyond 5 s logs FATAL and starts nothing (no announcement, no pose),
        and the manager goes on running the other bases."""
        # the manager's list names a nodelet once its onInit has returned, refused or not
        rospy.wait_for_service("/base_manager/list", 20.0)
        listing = rospy.ServiceProxy("/base_manager/list", NodeletList)
        deadline = rospy.get_time() + 20.0
        while "/absurd/sim_base" not in listing().nodelets and rospy.get_time() < deadline:
            rospy.sleep(0.2)
        self.assertIn("/absurd/sim_base", listing().nodelets, "the absurd simulated base was never loaded")
        while "/sim/base_pose" not in self.topics() and rospy.get_time() < deadline:
            rospy.sleep(0.2)
        topics = self.topics()
        self.assertIn("/sim/base_pose", topics)
        self.assertNotIn("/absurd/sim/base_pose", topics)
        self.assertNotIn("/absurd/sim/synthetic_source", topics)

    @staticmethod
    def topics():
        return [t for t, _ in rospy.get_published_topics()]

    def test_drive_timeout_health_reenable(self):
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 15.0), "base never became healthy")
        self.command = (0.3, 0.2)
        self.assertIsNotNone(self.odom.wait_for(lambda m: abs(m.twist.twist.linear.x - 0.3) < 0.01, 5.0),
                             "odometry never reached 0.3 m/s")
        w = self.odom.wait_for(lambda m: True, 1.0).twist.twist.angular.z
        self.assertAlmostEqual(w, 0.2, delta=0.01)  # Double-Ackermann round trip through the steering angle

        # the command source goes silent: the driver's own 100 ms timeout stops the base, well before the
        # base's 500 ms (0.3 m/s at 1 m/s^2 takes 0.3 s more)
        self.command = None
        t0 = rospy.get_time()
        stopped = self.odom.wait_for(lambda m: abs(m.twist.twist.linear.x) < 1e-3, 2.0)
        self.assertIsNotNone(stopped)
        self.assertLess(rospy.get_time() - t0, 0.55)

        # NaN commands never reach the wire: the base stays still
        self.command = (float("nan"), 0.0)
        rospy.sleep(0.5)
        self.assertLess(abs(self.speed()), 1e-3)
        self.command = None

        # the base falls back to standby: unhealthy, then a new 0x421 brings it back
        self.fault_pub.publish(String(data="standby"))
        self.assertIsNotNone(self.healthy.wait_for(lambda m: not m.data, 2.0), "standby not reported")
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 3.0), "CAN mode not re-enabled")
        def base_values(a):
            for s in a.status:
                v = {x.key: x.value for x in s.values}
                if "can_mode_reenables_sent" in v:
                    return v
            return None

        # diagnostics come at 1 Hz: wait for one from after the fault
        d = self.diag.wait_for(lambda a: base_values(a) is not None and int(base_values(a)["fell_out_of_can_mode"]) >= 1, 5.0)
        self.assertIsNotNone(d, "no base diagnostics counting the fall out of CAN mode")
        self.assertGreaterEqual(int(base_values(d)["rejected_commands"]), 1)
        self.stop = True

    def test_simulated_base_turns_on_the_double_ackermann_circle(self):
        """The driver's choice, read from the 0x111 frames it sends: for R = v / omega the inner wheel angle of a
        Double-Ackermann base is delta = atan(L / (2 (R - W / 2))). The simulated base's true path, driven by
        those frames, is a circle of the radius that angle gives, R = L / (2 tan delta) + W / 2."""
        self.assertIsNotNone(self.healthy.wait_for(lambda m: m.data, 15.0), "base never became healthy")
        poses = Collector("sim/base_pose", Pose2D)
        frames = Collector("sim/base_rx", CanFrame)
        v, w = 0.3, 0.25
        self.command = (v, w)
        wheelbase, track = 0.494, 0.364

        def field(f, i):  # big-endian int16 at bytes i, i+1, in 0.001 units
            x = f.data[i] << 8 | f.data[i + 1]
            return (x - 65536 if x & 0x8000 else x) / 1000.0
        # a window in which this test's own publisher stalled past the driver's timeout (a busy host: the driver
        # then rightly sends zero) is measured again, and said so
        for attempt in range(1, WINDOW_TRIES + 1):
            self.assertIsNotNone(self.odom.wait_for(lambda m: abs(m.twist.twist.linear.x - v) < 0.005, 6.0))
            rospy.sleep(1.0)  # steering settled
            t0 = rospy.get_time()
            rospy.sleep(6.0)
            pts = [(p.x, p.y) for p in poses.since(t0)]
            sent = [f for f in frames.since(t0) if f.id == 0x111]
            timed_out = sum(1 for f in sent if field(f, 0) == 0.0)
            if not timed_out:
                break
            self.assertLess(attempt, WINDOW_TRIES, "the driver's timeout fired in every window (%d frames)" % timed_out)
            print("window %d: %d zero frames after this test's publisher stalled; again" % (attempt, timed_out))
        self.command = None
        self.stop = True
        self.assertGreater(len(sent), 100)
        steering = {field(f, 6) for f in sent}
        self.assertEqual(len(steering), 1, "the wheel angle changed under a constant command: %s" % steering)
        delta = steering.pop()
        self.assertAlmostEqual(delta, math.atan(wheelbase / (2.0 * (v / w - track / 2.0))), delta=0.0006)  # 1 mrad steps
        self.assertEqual({field(f, 0) for f in sent}, {v})
        self.assertGreater(len(pts), 200)
        # least-squares circle: x^2 + y^2 + D x + E y + F = 0
        import numpy as np
        a = np.array([[x, y, 1.0] for x, y in pts])
        b = -np.array([x * x + y * y for x, y in pts])
        d, e, f = np.linalg.lstsq(a, b, rcond=None)[0]
        radius = math.sqrt(d * d / 4 + e * e / 4 - f)
        expected = wheelbase / (2.0 * math.tan(delta)) + track / 2.0
        self.assertAlmostEqual(radius, expected, delta=0.01 * expected)
        residual = max(abs(math.hypot(x + d / 2, y + e / 2) - radius) for x, y in pts)
        self.assertLess(residual, 0.005)
        # distance per second along the path is the speed: the base integrates the time that passed
        arc = sum(math.hypot(x2 - x1, y2 - y1) for (x1, y1), (x2, y2) in zip(pts, pts[1:]))
        self.assertAlmostEqual(arc / (len(pts) - 1) * 50.0, v, delta=0.02)


if __name__ == "__main__":
    rospy.init_node("test_ranger_base")
    rostest.rosrun("fuzzy_walker", "ranger_base_" + rospy.get_param("~link", "inproc:").split(":")[0], RangerBase,
                   sys.argv)
