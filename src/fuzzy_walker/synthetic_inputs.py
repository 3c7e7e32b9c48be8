"""Synthetic handle wrench and BODY_18 skeleton for a left / straight / right / idle intent (demo.launch).

Publishes ft/raw (geometry_msgs/WrenchStamped, in ~ft_frame) and ft/healthy like the F/T driver would, and
body/skeleton_raw (fuzzy_walker/Skeleton, in ~camera_frame) like the camera path would, so the whole graph runs
without hardware. The skeleton stands behind the walker with the profile's working arm (profile/side)
abducted by the scenario's angle (the profile's centre for that intent) and the profile's torque centre for
that intent on the handle.

It is a synthetic source: it announces itself on sim/synthetic_source and stops if a real base is on the
master (fuzzy_walker.synthetic_guard).
"""
import rospy
import tf2_ros
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool, String
from fuzzy_walker.msg import Skeleton

from fuzzy_walker.sim.skeleton import body18, in_frame, skeleton_message
from fuzzy_walker.synthetic_guard import SyntheticSourceGuard

SCENARIOS = ("left", "straight", "right", "idle")


def intent_terms(side):
    """Which profile terms a scenario's intent uses: (angle term, torque term) per scenario.

    Right arm: a left turn is High abduction and Positive (counter-clockwise) torque, a right turn Low and
    Negative. Left arm: abduction rises towards the other side, so High is the right-turn angle (High x
    Negative is Sharp Right in the mirrored rule table) and Low x Positive the left turn."""
    if side == "right":
        return {"left": ("high", "positive"), "straight": ("middle", "neutral"), "right": ("low", "negative")}
    return {"left": ("low", "positive"), "straight": ("middle", "neutral"), "right": ("high", "negative")}


def main():
    rospy.init_node("synthetic_inputs")
    scenario = rospy.get_param("~scenario", "straight")
    side = rospy.get_param("profile/side", "right")
    ft_frame = rospy.get_param("~ft_frame", "ft_sensor")
    camera_frame = rospy.get_param("~camera_frame", "zed2i_left_camera_frame")
    push = rospy.get_param("~push_force", 16.0)  # [N]
    lean = rospy.get_param("~lean_force", 15.0)  # [N] downward on the handle: a user leans on a walker
    ft_rate = rospy.get_param("~ft_rate", 100.0)
    skeleton_rate = rospy.get_param("~skeleton_rate", 30.0)
    if scenario not in SCENARIOS or side not in ("right", "left"):
        rospy.logfatal("synthetic_inputs: scenario must be one of %s and profile/side right or left (got %s, %s)",
                       ", ".join(SCENARIOS), scenario, side)
        return 2
    guard = SyntheticSourceGuard("synthetic_inputs")
    # the profile's centres (loaded into ~), as the fuzzy terms of this user read them
    angle, torque = {}, {}
    for s, (a_term, t_term) in intent_terms(side).items():
        angle[s] = rospy.get_param("~angle_%s_center" % a_term)
        torque[s] = rospy.get_param("~torque_%s_center" % t_term)
    # Faults for the safety tests, on synthetic/fault: none, no_hand (the hand lets go: zero wrench), ft_silent (no wrench),
    # ft_unhealthy (the stand-in driver reports unhealthy), camera_lost (no skeleton)
    fault = {"now": "none"}
    rospy.Subscriber("synthetic/fault", String, lambda m: fault.update(now=m.data))
    healthy_pub = rospy.Publisher("ft/healthy", Bool, queue_size=2, latch=True)
    wrench_pub = rospy.Publisher("ft/raw", WrenchStamped, queue_size=10)
    skel_pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=5)
    buf = tf2_ros.Buffer()
    tf2_ros.TransformListener(buf)

    def publish(pub, msg):
        try:
            pub.publish(msg)
        except rospy.ROSException:  # shutting down
            pass

    def publish_healthy(_):
        if guard.allowed():
            publish(healthy_pub, Bool(data=fault["now"] != "ft_unhealthy"))

    def publish_wrench(_):
        if fault["now"] == "ft_silent" or not guard.allowed():
            return
        w = WrenchStamped()
        w.header.stamp = rospy.Time.now()
        w.header.frame_id = ft_frame
        if scenario != "idle" and fault["now"] != "no_hand":  # no_hand: the hand is off, nothing on the sensor
            w.wrench.force.x = push
            w.wrench.force.z = -lean
            w.wrench.torque.z = torque[scenario]
        publish(wrench_pub, w)

    def publish_skeleton(_):
        if scenario == "idle" or fault["now"] == "camera_lost" or not guard.allowed():
            return
        try:
            t = buf.lookup_transform(camera_frame, "base_link", rospy.Time(0))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
            return
        joints = in_frame(body18(angle[scenario], side=side), t.transform)
        msg = skeleton_message(joints, rospy.Time.now(), camera_frame, confidence=0.95)
        publish(skel_pub, msg)

    rospy.Timer(rospy.Duration(1.0 / ft_rate), publish_wrench)
    rospy.Timer(rospy.Duration(0.05), publish_healthy)  # stands in for the F/T driver's ft/healthy
    rospy.Timer(rospy.Duration(1.0 / skeleton_rate), publish_skeleton)
    rospy.spin()
    return 1 if guard.real_base else 0
