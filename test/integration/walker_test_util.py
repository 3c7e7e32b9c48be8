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


def arm_walker(test, tare=True, enable_base=False, wait=30.0, hands_off=None):
    """Arms the walker as a lab does (the arm tool's function, fuzzy_walker.arm: ft/tare with nobody touching the
    handle, then safety/arm), retrying while the graph comes up; fails `test` with the supervisor's answer if it
    will not arm. hands_off: the synthetic/fault publisher of a demo, to take the synthetic hand off first (it
    grips again when the caller clears the fault)."""
    from std_msgs.msg import String
    from fuzzy_walker.arm import arm
    if hands_off is not None:
        wait_for_subscriber(hands_off)
        hands_off.publish(String(data="no_hand"))
        rospy.sleep(0.8)  # released 0.1 s after the doubt, and a tare's 50 samples (0.5 s at 100 Hz) of an empty handle
    ok, msg = arm(tare=tare, enable_base=enable_base, wait=wait, say=lambda m: None)
    test.assertTrue(ok, "the walker would not arm: %s" % msg)
    return msg
