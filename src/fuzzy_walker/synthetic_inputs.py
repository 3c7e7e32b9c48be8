"""Synthetic handle wrench and BODY_18 skeleton for a left / straight / right / idle intent (demo.launch).

Publishes ft/raw (geometry_msgs/WrenchStamped, in ~ft_frame) and ft/healthy like the F/T driver would, and
body/skeleton_raw (fuzzy_walker/Skeleton, in ~camera_frame) like the camera path would, so the whole graph runs
without hardware. The skeleton stands behind the walker with the profile's working arm (profile/side)
abducted by the scenario's angle (the profile's centre for that intent) and the profile's torque centre for
that intent on the handle.

The synthetic participant behaves as a person at the walker would: hands off the handle until the walker is
armed (safety/state armed), then, after ~grip_delay, the push and lean on the handle; it keeps holding after that
(a stop or a disarm does not make it let go). The demo is armed by a person, as the walker is: `rosrun
fuzzy_walker arm --tare`.

It is a synthetic source: it announces itself on sim/synthetic_source and stops if a real base is on the
master (fuzzy_walker.synthetic_guard).
"""
import time

import rospy
import tf2_ros
from geometry_msgs.msg import WrenchStamped
from std_msgs.msg import Bool, String
from fuzzy_walker.msg import SafetyState, Skeleton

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
    grip_delay = rospy.get_param("~grip_delay", 0.5)  # [s] after the walker is armed, the hand takes the handle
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
    # Faults for the safety tests, on synthetic/fault: none, no_hand (the hand lets go: zero wrench), hold (the hand
    # on the handle now, armed or not), fall (the user falls onto the handle: the load rises to fall_load within
    # 0.15 s and the push to fall_push), ft_silent (no wrench), ft_unhealthy (the stand-in driver reports
    # unhealthy), camera_lost (no skeleton)
    fault = {"now": "none", "since": time.monotonic()}
    fall_load = rospy.get_param("~fall_load", 600.0)  # [N]
    fall_push = rospy.get_param("~fall_push", 40.0)  # [N]

    def set_fault(m):
        fault.update(now=m.data, since=time.monotonic())
    rospy.Subscriber("synthetic/fault", String, set_fault)
    # hands off until the walker is armed, then the grip after grip_delay (monotonic: the demo's own wall time)
    armed_at = {"t": None}

    def safety(m):
        if m.armed and armed_at["t"] is None:
            armed_at["t"] = time.monotonic()
    rospy.Subscriber("safety/state", SafetyState, safety, queue_size=5)

    def hand_on():
        if fault["now"] == "no_hand":
            return False
        if fault["now"] in ("hold", "fall"):
            return True
        return armed_at["t"] is not None and time.monotonic() - armed_at["t"] >= grip_delay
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
        if scenario != "idle" and hand_on():  # off: nothing on the sensor
            w.wrench.force.x = push
            w.wrench.force.z = -lean
            w.wrench.torque.z = torque[scenario]
            if fault["now"] == "fall":  # falling onto the bar: the load and the push rise within 0.15 s
                k = min(1.0, (time.monotonic() - fault["since"]) / 0.15)
                w.wrench.force.x = push + k * (fall_push - push)
                w.wrench.force.z = -(lean + k * (fall_load - lean))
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
