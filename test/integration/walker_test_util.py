"""Helpers shared by the rostest scripts: collect messages for a while, with deadlines."""
import threading

import rospy


class Collector:
    """Subscribes to a topic and keeps every message with its arrival time."""

    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.items = []
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=100)

    def _cb(self, msg):
        with self.lock:
            self.items.append((rospy.get_time(), msg))

    def clear(self):
        with self.lock:
            self.items = []

    def since(self, t0):
        with self.lock:
            return [m for t, m in self.items if t >= t0]

    def wait_for(self, predicate, timeout):
        """Waits until predicate(latest message) holds; returns that message or None."""
        deadline = rospy.get_time() + timeout
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            with self.lock:
                last = self.items[-1][1] if self.items else None
            if last is not None and predicate(last):
                return last
            rospy.sleep(0.02)
        return None


def settle(collector, seconds):
    """Messages received over the next `seconds` (the graph keeps running meanwhile)."""
    t0 = rospy.get_time()
    rospy.sleep(seconds)
    return collector.since(t0)


def wait_for_subscriber(pub, timeout=10.0):
    """True once `pub` has a subscriber. A rospy publisher drops what it sends before the subscriber has
    connected, so a test that sets a simulator's input must wait for the connection first (left_arm.test lost
    its push that way once, and the walker "never drove")."""
    deadline = rospy.get_time() + timeout
    while pub.get_num_connections() == 0 and rospy.get_time() < deadline and not rospy.is_shutdown():
        rospy.sleep(0.02)
    return pub.get_num_connections() > 0


# Rules a loaded host can trip in a test's own Python sources (synthetic_inputs publishes the handle at 100 Hz
# and the supervisor's ft_timeout is 0.1 s): a disarm by one of these right after arming is the harness's delay,
# not the behaviour under test, which safety_ft_stale.test checks on its own.
HOST_STALLS = ("ft_stale",)


def arm_walker(test, tare=True, enable_base=False, wait=30.0, hands_off=None, hold=1.0, attempts=3):
    """Arms the walker as a lab does (the arm tool's function, fuzzy_walker.arm: ft/tare with nobody touching the
    handle, then safety/arm), retrying while the graph comes up; fails `test` with the supervisor's answer if it
    will not arm. hands_off: the synthetic/fault publisher of a demo, to take the synthetic hand off first (it
    grips again when the caller clears the fault). The arming must then hold for `hold` seconds: one lost to a
    HOST_STALLS rule is reported on stderr and armed again (the hand taken off first; the tare still holds after
    a gap this short), up to `attempts` times in all."""
    import sys
    from std_msgs.msg import String
    from fuzzy_walker.msg import SafetyState
    from fuzzy_walker.arm import arm
    state = Collector("safety/state", SafetyState)
    fault, restore = hands_off, None
    for attempt in range(1, attempts + 1):
        if fault is not None:
            wait_for_subscriber(fault)
            fault.publish(String(data="no_hand"))
            rospy.sleep(0.8)  # released 0.1 s after the doubt, and a tare's 50 samples (0.5 s at 100 Hz) of an empty handle
        ok, msg = arm(tare=tare, enable_base=enable_base, wait=wait, say=lambda m: None)
        test.assertTrue(ok, "the walker would not arm: %s" % msg)
        if restore is not None:
            restore.publish(String(data="none"))  # the hand takes the handle again, as before the stall
        state.clear()
        seen = settle(state, hold)
        # messages of one connection arrive in order, but one published before the arming can arrive after it
        # (a busy host): the arming is judged from its first armed state on
        first = next((i for i, m in enumerate(seen) if m.armed), None)
        lost = (seen[-1] if seen else None) if first is None else next((m for m in seen[first:] if not m.armed), None)
        if lost is None:
            state.sub.unregister()
            return msg
        test.assertIn(lost.rule, HOST_STALLS, "disarmed within %.1f s of arming: %s (%s)" % (hold, lost.rule, lost.latched))
        test.assertLess(attempt, attempts, "disarmed by %s within %.1f s of arming, %d times" % (lost.rule, hold, attempts))
        sys.stderr.write("arm_walker: disarmed by %s (%s) within %.1f s of arming, attempt %d: this host delayed the "
                         "synthetic source; arming again\n" % (lost.rule, lost.latched, hold, attempt))
        if fault is None:
            fault = restore = rospy.Publisher("synthetic/fault", String, queue_size=1, latch=True)
            test.assertTrue(wait_for_subscriber(fault), "disarmed by %s and no synthetic source to take the hand "
                            "off before arming again" % lost.rule)
        tare = False
