#!/usr/bin/env python3
"""The walker's wall clock set back (NTP, a user) while it drives. The manager runs with the clock_shift fixture
preloaded (clock_shift_exec): its CLOCK_REALTIME, hence ros::Time, steps back by `step` seconds at the instant this
test writes the offset file; its monotonic clock does not. A watchdog on the wall clock fails in one way: an input
that stopped just before a step back looks ~60 s younger than it is, so its timeout does not come for a minute.
So each watchdog is tested by stopping its input and stepping the clock back LEAD_SHARE of its timeout later:
- nothing stops for a step by itself;
- a silent F/T sensor: the F/T heartbeat (ft/healthy false), the controllers (handle input invalid) and the
  supervisor (cmd/safe zero) all fire;
- the supervisor unloaded mid-drive: the base's command watchdog sends zero 0x111 frames;
- the controller unloaded: the supervisor's command watchdog (bad_command, cmd/safe zero).
The test decides when the clock steps, so the only timing it cannot decide is its own scheduling between stopping
an input and writing the offset; a placement its process missed (descheduled past the deadline) is tried again,
up to PLACEMENT_TRIES times, and said so. Times here are this test's own (unshifted) clock."""
import math
import os
import struct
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

from walker_test_util import arm_walker, Collector, wait_for_subscriber

DRIVING = lambda m: m.twist.linear.x > 0.2  # noqa: E731  straight and slow: no camera, vision degraded
STOPPED = lambda m: m.twist.linear.x == 0.0 and m.twist.angular.z == 0.0  # noqa: E731
LEAD_SHARE = 0.3  # the step comes this share of the watchdog's timeout after the input stopped
PLACEMENT_TRIES = 6  # a step this process wrote too late (descheduled, or a slow unload) is tried again, this often


def linear(frame):
    v = frame.data[0] << 8 | frame.data[1]
    return (v - 65536 if v & 0x8000 else v) / 1000.0


class ClockStep(unittest.TestCase):
    def setUp(self):
        self.clock_file, self.step = rospy.get_param("~clock_file"), rospy.get_param("~step")
        self.offset = 0.0
        self.odom = Collector("base/odom", Odometry)  # stamped with the manager's ros::Time::now(), 50 Hz
        self.wrench = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=1, latch=True)

    def write_offset(self, offset):
        """The manager's CLOCK_REALTIME is `offset` [s] off from now on (the fixture reads it on every call)."""
        fd = os.open(self.clock_file, os.O_WRONLY)  # never truncated: the manager has it mapped
        try:
            os.pwrite(fd, struct.pack("<q", int(round(offset * 1e9))), 0)
        finally:
            os.close(fd)

    def wait_offset(self, offset, seconds):
        """True once the manager's odometry is stamped `offset` behind this process's wall clock."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            with self.odom.lock:
                stamps = [m.header.stamp.to_sec() for _, m in self.odom.items[-20:]]
            if any(abs(st - time.time() - offset) < 0.5 for st in stamps):
                return True
            rospy.sleep(0.01)
        return False

    def step_back(self):
        """A step now: for "a step stops nothing"."""
        self.offset += self.step
        self.write_offset(self.offset)
        self.assertTrue(self.wait_offset(self.offset, 3.0), "the manager's clock did not step to %+d s" % self.offset)

    def stop_then_step(self, stop, deadline):
        """stop() an input, then step the manager's clock back LEAD_SHARE of `deadline` later. Returns the
        time.monotonic() of the stop, or None when this process wrote the step too late (past the deadline)."""
        lead = LEAD_SHARE * deadline
        self.offset += self.step
        t_stop = time.monotonic()
        stop()
        time.sleep(lead)
        self.write_offset(self.offset)
        took = time.monotonic() - t_stop
        self.assertTrue(self.wait_offset(self.offset, 3.0), "the manager's clock did not step to %+d s" % self.offset)
        print("  the clock stepped %.0f ms after the stop (watchdog deadline %.0f ms)" % (1000 * took, 1000 * deadline))
        return t_stop if took < deadline else None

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

    def push(self, force, load):
        w = WrenchStamped()
        w.wrench.force.x, w.wrench.force.z = force, -load
        self.wrench.publish(w)

    def walk(self, safe, what):
        """Hands off, tared and armed as a lab does, then a push and a lean held by the simulated sensor."""
        self.push(0.0, 0.0)
        rospy.sleep(0.3)
        arm_walker(self)
        self.push(16.0, 15.0)
        self.assertIsNotNone(safe.wait_for(DRIVING, 40.0), "never drove (%s)" % what)

    def test_watchdogs_fire_across_a_step_back(self):
        safe = Collector("cmd/safe", TwistStamped)
        ft_healthy = Collector("ft/healthy", Bool)
        ctrl = Collector("controller/state", ControllerState)
        state = Collector("safety/state", SafetyState)
        frames = Collector("sim/base_rx", CanFrame)
        ft_fault = rospy.Publisher("sim/ft_fault", String, queue_size=1, latch=True)
        unload = rospy.ServiceProxy("walker_manager/unload_nodelet", NodeletUnload)
        load = rospy.ServiceProxy("walker_manager/load_nodelet", NodeletLoad)
        self.assertTrue(wait_for_subscriber(self.wrench), "sim_ft_sensor never subscribed to sim/ft_wrench")
        self.walk(safe, "at the start")

        # a step by itself stops nothing
        t0 = rospy.get_time()
        self.step_back()
        self.step_back()
        rospy.sleep(2.0)
        with safe.lock:
            after = [m for t, m in safe.items if t >= t0]
        self.assertTrue(after and all(DRIVING(m) for m in after), "the walker stopped for the step")

        # a silent sensor, then a step inside its timeout: the F/T heartbeat, the controllers and the supervisor
        for attempt in range(PLACEMENT_TRIES):
            t_fault = self.stop_then_step(lambda: ft_fault.publish(String(data="silence")), 0.1)
            if t_fault is not None:
                self.fires(ft_healthy, lambda m: not m.data, t_fault, 0.3, "F/T heartbeat: unhealthy")
                self.fires(ctrl, lambda m: not m.handle_valid, t_fault, 0.3, "controller: handle input invalid")
                self.fires(safe, STOPPED, t_fault, 0.4, "supervisor: cmd/safe zero")
                self.assertIn(state.wait_for(lambda m: True, 1.0).rule, ("ft_stale", "ft_unhealthy"))
            ft_fault.publish(String(data="none"))
            self.walk(safe, "after the silent sensor")
            if t_fault is not None:
                break
            print("  placement %d missed: this process wrote the step past the deadline; again" % (attempt + 1))
        self.assertIsNotNone(t_fault, "the step never fell inside the F/T watchdogs' deadline")

        # the base: its commands stop mid-drive (the supervisor unloaded), then a step
        for attempt in range(PLACEMENT_TRIES):
            placed = self.stop_then_step(lambda: unload(name="/safety_supervisor"), 0.1)
            with safe.lock:
                last = safe.items[-1][0]
            # polled for up to 6 s: this process may itself be slow to receive them; the reaction is judged on
            # the arrivals
            zero, deadline = [], time.monotonic() + 6.0
            while not zero and time.monotonic() < deadline:
                rospy.sleep(0.05)
                with frames.lock:
                    zero = [t for t, f in frames.items if t > last and f.id == 0x111 and linear(f) == 0.0]
            if placed is not None:
                with frames.lock:
                    after = [(t - last, linear(f)) for t, f in frames.items if t > last and f.id == 0x111]
                    before = [(t - last, linear(f)) for t, f in frames.items if t <= last and f.id == 0x111][-3:]
                self.assertTrue(zero, "the base kept its last command: %d 0x111 frames after the last cmd/safe "
                                "(first: %s; just before it: %s)" % (len(after), after[:5], before))
                print("base: zero 0x111 %.3f s after the last cmd/safe (cmd_timeout 0.1 s, a 20 ms tick)" % (
                    zero[0] - last))
                self.assertLess(zero[0] - last, 0.3)
            # the reloaded supervisor starts disarmed, as at launch
            load(name="/safety_supervisor", type="fuzzy_walker/SafetySupervisor", remap_source_args=[],
                 remap_target_args=[], my_argv=[], bond_id="")
            self.walk(safe, "with the reloaded supervisor")
            if placed is not None:
                break
            print("  placement %d missed; again" % (attempt + 1))
        self.assertIsNotNone(placed, "the step never fell inside the base watchdog's deadline")

        # the supervisor: its commands stop (the controller unloaded), then a step
        for attempt in range(PLACEMENT_TRIES):
            t_fault = self.stop_then_step(lambda: unload(name="/fuzzy_controller"), 0.25)
            if t_fault is not None:
                self.fires(safe, STOPPED, t_fault, 0.5, "supervisor: cmd/safe zero without commands")
                self.assertEqual(state.wait_for(lambda m: m.rule == "bad_command", 1.0).rule, "bad_command")
                break
            load(name="/fuzzy_controller", type="fuzzy_walker/FuzzyController", remap_source_args=[],
                 remap_target_args=[], my_argv=[], bond_id="")
            self.walk(safe, "with the reloaded controller")
            print("  placement %d missed; again" % (attempt + 1))
        self.assertIsNotNone(t_fault, "the step never fell inside the supervisor's command deadline")
        os.remove(self.clock_file)


if __name__ == "__main__":
    rospy.init_node("test_clock_step")
    rostest.rosrun("fuzzy_walker", "clock_step", ClockStep, sys.argv)
