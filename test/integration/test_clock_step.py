#!/usr/bin/env python3
"""The walker's wall clock set back (NTP, a user) while it drives. The manager runs under libfaketime
(faketime_exec): its CLOCK_REALTIME, hence ros::Time, steps back by ~step seconds each time this test writes
the clock file, its monotonic clock does not. A watchdog on the wall clock fails in one way: an input that
stopped just before a step back looks ~60 s younger than it is, so its timeout does not come for a minute.
So each watchdog is tested by stopping its input and stepping the clock back at once, inside its timeout:
- nothing stops for a step by itself;
- a silent F/T sensor: the F/T heartbeat (ft/healthy false), the controllers (handle input invalid) and the
  supervisor (cmd/safe zero) all fire;
- the supervisor unloaded mid-drive: the base's command watchdog sends zero 0x111 frames;
- the controller unloaded: the supervisor's command watchdog (bad_command, cmd/safe zero).
Times here are this test's own (unfaked) clock."""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from fuzzy_walker.msg import CanFrame, ControllerState, SafetyState
from geometry_msgs.msg import TwistStamped, WrenchStamped
from nav_msgs.msg import Odometry
from nodelet.srv import NodeletLoad, NodeletUnload
from std_msgs.msg import Bool, String

from walker_test_util import Collector

DRIVING = lambda m: m.twist.linear.x > 0.2  # noqa: E731  straight and slow: no camera, vision degraded
STOPPED = lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0  # noqa: E731


def linear(frame):
    v = frame.data[0] << 8 | frame.data[1]
    return (v - 65536 if v & 0x8000 else v) / 1000.0


class ClockStep(unittest.TestCase):
    def setUp(self):
        self.clock_file, self.step = rospy.get_param("~clock_file"), rospy.get_param("~step")
        self.offset = 0
        self.refreshes = []  # real wall times [s] at which the manager's libfaketime took a new offset
        self.odom = Collector("base/odom", Odometry)  # stamped with the manager's ros::Time::now(), 50 Hz

    def write_offset(self, offset):
        with open(self.clock_file, "w") as f:
            f.write("%+d\n" % offset)

    def wait_offset(self, offset, seconds):
        """Waits for the manager's clock to be `offset` behind ours; the real wall time it changed (a whole
        second: libfaketime re-reads its file there), or None."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            with self.odom.lock:
                stamps = [m.header.stamp.to_sec() for _, m in self.odom.items[-200:]]
            for st in stamps:
                if abs(st - time.time() - offset) < 1.0:  # the first message on the new timeline
                    return math.floor(st - offset)
            rospy.sleep(0.02)
        return None

    def step_back(self):
        """A step now-ish (at the manager's next re-read), with no timing promise: for "a step stops nothing"."""
        self.offset += self.step
        self.write_offset(self.offset)
        t = self.wait_offset(self.offset, 6.0)
        self.assertIsNotNone(t, "the manager's clock did not step to %+d s" % self.offset)
        self.refreshes.append(t)

    def stop_then_step(self, stop, deadline):
        """stop() an input, and have the manager's clock step back `lead` seconds later, inside the watchdog's
        `deadline`: the next re-read is predicted from the cadence seen so far. Returns the time.monotonic() of
        the stop. Fails if the step did not fall inside (the cadence was not what it seemed)."""
        period = min(b - a for a, b in zip(self.refreshes, self.refreshes[1:]))
        lead = min(0.04, deadline / 3)
        t_next = self.refreshes[-1] + period
        while t_next - time.time() < 0.8:
            t_next += period
        self.offset += self.step
        rospy.sleep(t_next - 0.5 - time.time())
        self.write_offset(self.offset)
        rospy.sleep(max(0.0, t_next - lead - time.time()))
        t_stop_wall, t_stop = time.time(), time.monotonic()
        stop()
        t = self.wait_offset(self.offset, 2 * period + 1)
        self.assertIsNotNone(t, "the manager's clock did not step to %+d s" % self.offset)
        self.refreshes.append(t)
        print("  the clock stepped %+.0f ms after the stop (watchdog deadline %.0f ms)" % (
            1000 * (t - t_stop_wall), 1000 * deadline))
        self.assertTrue(0.0 <= t - t_stop_wall < deadline, "the step did not fall inside the watchdog's deadline")
        return t_stop

    def fires(self, collector, predicate, since, seconds, what):
        """predicate holds on a message of collector that arrived within `seconds` of `since` (time.monotonic())."""
        since_ros = rospy.get_time() - (time.monotonic() - since)  # the Collector's clock
        took = None
        while took is None and time.monotonic() - since < seconds + 2.0:
            with collector.lock:
                hit = [t for t, m in collector.items if t >= since_ros and predicate(m)]
            if hit:
                took = hit[0] - since_ros
            rospy.sleep(0.01)
        self.assertIsNotNone(took, "%s: never" % what)
        print("%s after %.3f s (allowed %.2f)" % (what, took, seconds))
        self.assertLess(took, seconds, what)

    def test_watchdogs_fire_across_a_step_back(self):
        safe = Collector("cmd/safe", TwistStamped)
        ft_healthy = Collector("ft/healthy", Bool)
        ctrl = Collector("controller/state", ControllerState)
        state = Collector("safety/state", SafetyState)
        frames = Collector("sim/base_rx", CanFrame)
        wrench = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=1, latch=True)
        ft_fault = rospy.Publisher("sim/ft_fault", String, queue_size=1, latch=True)
        unload = rospy.ServiceProxy("walker_manager/unload_nodelet", NodeletUnload)
        load = rospy.ServiceProxy("walker_manager/load_nodelet", NodeletLoad)
        w = WrenchStamped()
        w.wrench.force.x, w.wrench.force.z = 16.0, -15.0  # a push and a lean, held by the simulated sensor
        wrench.publish(w)
        self.assertIsNotNone(safe.wait_for(DRIVING, 40.0), "never drove")

        # a step by itself stops nothing; two of them show when this libfaketime re-reads its file
        self.step_back()
        t0 = rospy.get_time()
        self.step_back()
        rospy.sleep(2.0)
        with safe.lock:
            after = [m for t, m in safe.items if t >= t0]
        self.assertTrue(after and all(DRIVING(m) for m in after), "the walker stopped for the step")

        # a silent sensor, then at once a step: the F/T heartbeat, the controllers and the supervisor
        t_fault = self.stop_then_step(lambda: ft_fault.publish(String(data="silence")), 0.1)
        self.fires(ft_healthy, lambda m: not m.data, t_fault, 0.3, "F/T heartbeat: unhealthy")
        self.fires(ctrl, lambda m: not m.handle_valid, t_fault, 0.3, "controller: handle input invalid")
        self.fires(safe, STOPPED, t_fault, 0.4, "supervisor: cmd/safe zero")
        self.assertIn(state.wait_for(lambda m: True, 1.0).rule, ("ft_stale", "ft_unhealthy"))
        ft_fault.publish(String(data="none"))
        self.assertIsNotNone(safe.wait_for(DRIVING, 10.0), "did not drive again")

        # the base: its commands stop mid-drive (the supervisor unloaded), then a step
        self.stop_then_step(lambda: unload(name="/safety_supervisor"), 0.1)
        with safe.lock:
            last = safe.items[-1][0]
        # polled for up to 6 s: this process may itself be slow to receive them (a run here got 3.5 s of
        # sim/base_rx at once, 144 ms after the last cmd/safe); the reaction is judged below on the arrivals
        zero, deadline = [], time.monotonic() + 6.0
        while not zero and time.monotonic() < deadline:
            rospy.sleep(0.05)
            with frames.lock:
                zero = [t for t, f in frames.items if t > last and f.id == 0x111 and linear(f) == 0.0]
        with frames.lock:
            after = [(t - last, linear(f)) for t, f in frames.items if t > last and f.id == 0x111]
            before = [(t - last, linear(f)) for t, f in frames.items if t <= last and f.id == 0x111][-3:]
        self.assertTrue(zero, "the base kept its last command: %d 0x111 frames after the last cmd/safe (first: %s; "
                        "just before it: %s)" % (len(after), after[:5], before))
        print("base: zero 0x111 %.3f s after the last cmd/safe (cmd_timeout 0.1 s, a 20 ms tick)" % (zero[0] - last))
        self.assertLess(zero[0] - last, 0.3)

        # the supervisor: its commands stop (the controller unloaded), then a step
        load(name="/safety_supervisor", type="fuzzy_walker/SafetySupervisor", remap_source_args=[],
             remap_target_args=[], my_argv=[], bond_id="")
        self.assertIsNotNone(safe.wait_for(DRIVING, 15.0), "the reloaded supervisor never drove")
        t_fault = self.stop_then_step(lambda: unload(name="/fuzzy_controller"), 0.25)
        self.fires(safe, STOPPED, t_fault, 0.5, "supervisor: cmd/safe zero without commands")
        self.assertEqual(state.wait_for(lambda m: m.rule == "bad_command", 1.0).rule, "bad_command")
        os.remove(self.clock_file)


if __name__ == "__main__":
    rospy.init_node("test_clock_step")
    rostest.rosrun("fuzzy_walker", "clock_step", ClockStep, sys.argv)
