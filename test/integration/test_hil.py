#!/usr/bin/env python3
"""walker.launch with its hardware replaced at the real interfaces (hil.launch): preflight passes; a push with
the right shoulder raised ends in 0x111 frames that drive forward with the inner wheels steered left, and a push
at the straight-walking posture in frames that drive straight; with the camera gone, preflight fails naming the
skeletons, and with the F/T sensor silent, naming the F/T rate."""
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from fuzzy_walker.msg import CanFrame
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool, Float64, String

from fuzzy_walker.arm import call
from walker_test_util import arm_walker, Collector, wait_for_subscriber


def s16(hi, lo):
    v = hi << 8 | lo
    return v - 65536 if v & 0x8000 else v


def motion(frame):
    """0x111 fields in protocol units: linear [mm/s], angular [mrad/s], lateral [mm/s], steering [mrad]."""
    d = frame.data
    return s16(d[0], d[1]), s16(d[2], d[3]), s16(d[4], d[5]), s16(d[6], d[7])


def preflight():
    p = subprocess.run(["rosrun", "fuzzy_walker", "preflight", "--ft-rate", "1000", "--duration", "2"],
                       capture_output=True, text=True, timeout=60)
    print(p.stdout, p.stderr)
    return p.returncode, p.stdout


class Hil(unittest.TestCase):
    def push(self, force, torque):
        w = WrenchStamped()  # stamp zero: on the handle now
        w.wrench.force.x, w.wrench.torque.z = force, torque
        self.assertTrue(wait_for_subscriber(self.wrench_pub), "sim_ft_sensor never subscribed to sim/ft_wrench")
        for _ in range(5):  # the simulated sensor holds the last wrench it was given
            self.wrench_pub.publish(w)
            rospy.sleep(0.02)

    def frames_after(self, t0, seconds):
        rospy.sleep(seconds)
        return [motion(m) for m in self.frames.since(t0) if m.id == 0x111]

    def test_walker_on_simulated_hardware(self):
        # latched: a subscriber that connects late still gets the wrench the simulated sensor is to hold
        self.wrench_pub = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=10, latch=True)
        abduction = rospy.Publisher("test/abduction", Float64, queue_size=1, latch=True)
        camera = rospy.Publisher("test/camera", String, queue_size=1, latch=True)
        fault = rospy.Publisher("sim/ft_fault", String, queue_size=1, latch=True)
        self.frames = Collector("sim/base_rx", CanFrame)
        base = Collector("base/healthy", Bool)
        ft = Collector("ft/healthy", Bool)
        profile = {k: rospy.get_param("profile/" + k) for k in
                   ("angle_high_center", "angle_middle_center", "torque_positive_center", "torque_neutral_center")}
        abduction.publish(Float64(data=profile["angle_middle_center"]))
        self.push(0.0, 0.0)
        self.assertIsNotNone(base.wait_for(lambda m: m.data, 40.0), "the base never became healthy")
        self.assertIsNotNone(ft.wait_for(lambda m: m.data, 20.0), "the F/T driver never became healthy")

        # one diagnostics tree for rqt_robot_monitor, each group holding its device or stage: all OK, but for
        # /Safety, which warns while the walker is ready and disarmed, and is OK once armed
        agg = Collector("/diagnostics_agg", DiagnosticArray)
        groups = ("/Sensors", "/Camera", "/Base", "/Control", "/Safety")

        def tree(safety_level):
            def complete(m):
                names = {s.name: s.level for s in m.status}
                want = lambda g: safety_level if g == "/Safety" else 0  # noqa: E731
                return all(names.get(g) == want(g) and any(n.startswith(g + "/") for n in names) for g in groups)
            return complete
        last = lambda: [(s.name, s.level, s.message) for s in (agg.since(0)[-1:] or [DiagnosticArray()])[0].status]  # noqa: E731
        self.assertIsNotNone(agg.wait_for(tree(1), 20.0), "no complete diagnostics tree, disarmed: %s" % last())

        # standing, no hand on the handle: ready, and preflight lists every arming condition; the missing host
        # tare is a warning (the arming takes it: arm --tare, the session's s), then passes once taken
        rc, out = preflight()
        self.assertEqual(rc, 0, "preflight failed before the host tare:\n" + out)
        self.assertIn("WARN  arm: tared", out)
        self.assertTrue(call("ft/tare", 5.0)[0])
        rc, out = preflight()
        self.assertEqual(rc, 0, "preflight failed on the complete graph:\n" + out)
        self.assertNotIn("FAIL", out)
        for item in ("F/T rate", "tare", "skeletons", "working arm", "base mode", "battery", "tf frames", "safety",
                     "arm: tared", "arm: handle_released", "arm: base_link", "arm: working_side"):
            self.assertIn("PASS  " + item, out)
        arm_walker(self, tare=False)
        t_armed = rospy.get_time()
        self.assertIsNotNone(agg.wait_for(lambda m: m.header.stamp.to_sec() > t_armed and tree(0)(m), 20.0),
                             "no complete, all-OK diagnostics tree once armed: %s" % last())

        # a 16 N push with the right shoulder raised (the High centre) and the left-turn torque: Sharp Left
        abduction.publish(Float64(data=profile["angle_high_center"]))
        self.push(16.0, profile["torque_positive_center"])
        t0 = rospy.get_time()
        frames = self.frames_after(t0, 4.0)
        self.assertGreater(len(frames), 150, "0x111 is not streaming at 50 Hz")
        late = frames[-50:]
        self.assertTrue(all(lin > 300 for lin, _, _, _ in late), "not driving forward: %s" % late[-3:])
        # Double Ackermann: the turn is the inner wheels' angle (bytes 6-7), the angular and lateral fields stay 0;
        # the turn is tighter than the base can steer at that speed, so the angle is at its 0.698 rad limit
        self.assertTrue(all(ang == 0 and lat == 0 for _, ang, lat, _ in late), late[-3:])
        self.assertTrue(all(650 <= steer <= 698 for _, _, _, steer in late), "not steered left: %s" % late[-3:])

        # the straight-walking posture and torque: straight ahead
        abduction.publish(Float64(data=profile["angle_middle_center"]))
        self.push(16.0, profile["torque_neutral_center"])
        t0 = rospy.get_time()
        late = self.frames_after(t0, 3.0)[-25:]
        self.assertTrue(all(lin > 300 and abs(steer) <= 20 for lin, _, _, steer in late), "not straight: %s" % late[-3:])

        # no hand, and then one device missing at a time: preflight names it
        self.push(0.0, 0.0)
        camera.publish(String(data="off"))
        rospy.sleep(1.0)
        rc, out = preflight()
        self.assertEqual(rc, 1, out)
        self.assertIn("FAIL  skeletons", out)
        self.assertIn("PASS  F/T rate", out)
        camera.publish(String(data="on"))
        fault.publish(String(data="silence"))
        rospy.sleep(1.0)
        rc, out = preflight()
        self.assertEqual(rc, 1, out)
        self.assertIn("FAIL  F/T rate", out)
        self.assertIn("PASS  skeletons", out)
        fault.publish(String(data="none"))


if __name__ == "__main__":
    rospy.init_node("test_hil")
    rostest.rosrun("fuzzy_walker", "hil", Hil, sys.argv)
