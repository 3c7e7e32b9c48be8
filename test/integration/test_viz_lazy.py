#!/usr/bin/env python3
"""WalkerViz subscribes to its inputs only while viz/markers has a subscriber: walker.launch (hil.launch, the
simulated Axia80 at 1 kHz) with nobody on viz/markers has nobody on ft/wrench, so the handle stage builds no
wrench message per F/T sample; a marker subscriber brings the subscription and the wrench arrow; without it the
subscription goes again."""
import sys
import unittest

import rosgraph
import rospy
import rostest
from visualization_msgs.msg import MarkerArray

from walker_test_util import Collector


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


class VizLazy(unittest.TestCase):
    def test_inputs_follow_the_marker_subscribers(self):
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


if __name__ == "__main__":
    rospy.init_node("test_viz_lazy")
    rostest.rosrun("fuzzy_walker", "viz_lazy", VizLazy, sys.argv)
