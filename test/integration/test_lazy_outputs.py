#!/usr/bin/env python3
"""Outputs that nothing in the walker's graph reads cost nothing until someone subscribes, in walker.launch
(hil.launch, the simulated Axia80 at 1 kHz):
- WalkerViz subscribes to its inputs only while viz/markers has a subscriber: with nobody there, nobody is on
  ft/wrench, so the handle stage builds no wrench message per F/T sample; a marker subscriber brings the
  subscription and the wrench arrow; without it the subscription goes again;
- the baseline AdmittanceController steps only while cmd/admittance (or its state) has a subscriber: idle in
  its diagnostics without one, commanding at its rate with one, idle again after."""
import sys
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistStamped
from visualization_msgs.msg import MarkerArray

from walker_test_util import Collector, settle


def subscribers(topic):
    _, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    return next((nodes for t, nodes in subs if t == topic), [])


def wait_until(predicate, timeout):
    deadline = rospy.get_time() + timeout
    while rospy.get_time() < deadline and not rospy.is_shutdown():
        if predicate():
            return True
        rospy.sleep(0.1)
    return predicate()


class LazyOutputs(unittest.TestCase):
    def test_viz_inputs_follow_the_marker_subscribers(self):
        wrench = rospy.resolve_name("ft/wrench")
        # the graph is up once the viz publisher exists; it must not have subscribed to anything
        markers = rospy.resolve_name("viz/markers")
        published = lambda: any(t == markers for t, _ in rosgraph.Master(rospy.get_name()).getPublishedTopics(""))  # noqa: E731
        self.assertTrue(wait_until(published, 30.0), "walker.launch did not come up")
        rospy.sleep(2.0)
        self.assertEqual(subscribers(wrench), [], "ft/wrench is subscribed with nobody on viz/markers")
        viz = Collector("viz/markers", MarkerArray)
        self.assertTrue(wait_until(lambda: "/walker_manager" in subscribers(wrench), 10.0),
                        "WalkerViz did not subscribe to ft/wrench for a marker subscriber")
        self.assertTrue(wait_until(lambda: any(m.ns == "wrench_force" for _, a in list(viz.items) for m in a.markers), 10.0),
                        "no wrench arrow in viz/markers")
        viz.sub.unregister()
        self.assertTrue(wait_until(lambda: subscribers(wrench) == [], 10.0),
                        "ft/wrench still subscribed after the last marker subscriber left: %s" % subscribers(wrench))
        # a new subscriber starts it all again (the marker timer was stopped with the inputs)
        again = Collector("viz/markers", MarkerArray)
        self.assertTrue(wait_until(lambda: any(m.ns == "wrench_force" for _, a in list(again.items) for m in a.markers), 10.0),
                        "no markers for a second subscriber after the first left")
        again.sub.unregister()

    def admittance_active(self, diag, timeout):
        """The admittance controller's 'active' diagnostic value, once it has reported after now. The updater's
        first status ("Node starting up", no values) is not a report (a fresh-clone run read it as None)."""
        t0 = rospy.get_time()
        deadline = t0 + timeout
        while rospy.get_time() < deadline:
            for arr in reversed(diag.since(t0)):
                for st in arr.status:
                    values = dict((v.key, v.value) for v in st.values)
                    if "admittance_controller" in st.name and "active" in values:
                        return values["active"], st.message
            rospy.sleep(0.1)
        return None, "no diagnostics from admittance_controller"

    def test_the_baseline_controller_runs_only_for_a_subscriber(self):
        diag = Collector("/diagnostics", DiagnosticArray)
        active, message = self.admittance_active(diag, 30.0)
        self.assertEqual(active, "False", message)
        self.assertIn("idle", message)
        cmd = Collector("cmd/admittance", TwistStamped)
        self.assertIsNotNone(cmd.wait_for(lambda m: True, 10.0), "no cmd/admittance for a subscriber")
        self.assertGreater(len(settle(cmd, 2.0)), 80, "cmd/admittance below its 50 Hz for a subscriber")
        rospy.sleep(1.5)  # a diagnostics period with the subscriber in place
        self.assertEqual(self.admittance_active(diag, 5.0)[0], "True")
        cmd.sub.unregister()
        rospy.sleep(1.5)
        self.assertEqual(self.admittance_active(diag, 5.0)[0], "False")


if __name__ == "__main__":
    rospy.init_node("test_lazy_outputs")
    rostest.rosrun("fuzzy_walker", "lazy_outputs", LazyOutputs, sys.argv)
