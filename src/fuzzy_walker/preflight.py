"""Is the walker ready? Checks the running graph (walker.launch) and prints one PASS/FAIL line per item, with the
measured value, the expected one and, on a FAIL, what to do about it.

  rosrun fuzzy_walker preflight [--duration 3] [--ft-rate HZ] [--camera zed|rgbd|webcam|external|none]

Items: the F/T driver (record rate, status word, losses), the tare with no hand on the handle, the skeletons
(rate, the working side's shoulder, elbow and hip), the base (CAN command mode, vehicle state, error code,
battery, and its own command timeout as base_timeout_check measured it into the walker file), every frame of the
walker's robot model in tf, the safety state, and each condition the safety supervisor arms on (safety/arm).
Preflight never arms the walker. Exit status: 0 all PASS, 1 any FAIL, 2 bad usage or no ROS master.
"""
import argparse
import math
import threading
import time

PASS, FAIL, INFO, WARN = "PASS", "FAIL", "INFO", "WARN"
JOINTS = {"right": (2, 3, 8), "left": (5, 6, 11)}  # BODY_18 shoulder, elbow, hip


class Check:
    """ok: True PASS, False FAIL, None INFO, WARN a warning that does not stop the walker (printed with advice)."""

    def __init__(self, item, ok, measured, expected, advice=""):
        self.item, self.ok, self.measured, self.expected, self.advice = item, ok, measured, expected, advice

    def line(self):
        verdict = {True: PASS, False: FAIL, None: INFO}.get(self.ok, WARN)
        if self.ok == WARN and self.advice:
            return "%s  %-14s %s (expected %s)\n      -> %s" % (verdict, self.item, self.measured, self.expected, self.advice)
        text = "%s  %-14s %s (expected %s)" % (verdict, self.item, self.measured, self.expected)
        if self.ok is False and self.advice:
            text += "\n      -> " + self.advice
        return text


class Listener:
    """Everything preflight listens to, gathered for `duration` seconds."""

    def __init__(self, rospy):
        from diagnostic_msgs.msg import DiagnosticArray
        from fuzzy_walker.msg import SafetyState, Skeleton
        from geometry_msgs.msg import WrenchStamped
        from sensor_msgs.msg import BatteryState

        self.lock = threading.Lock()
        self.diag = {}  # status name -> latest DiagnosticStatus
        self.wrench = []  # (force magnitude, torque magnitude)
        self.skeletons = []  # (arrival time, the working side's three joints valid)
        self.battery = None
        self.safety = None
        self.side = None
        self.subs = [
            rospy.Subscriber("/diagnostics", DiagnosticArray, self._diag, queue_size=50),
            rospy.Subscriber("ft/wrench", WrenchStamped, self._wrench, queue_size=200),
            rospy.Subscriber("body/skeleton", Skeleton, self._skeleton, queue_size=50),
            rospy.Subscriber("base/battery", BatteryState, lambda m: setattr(self, "battery", m), queue_size=2),
            rospy.Subscriber("safety/state", SafetyState, lambda m: setattr(self, "safety", m), queue_size=5),
        ]

    def _diag(self, m):
        with self.lock:
            for s in m.status:
                self.diag[s.name] = s

    def _wrench(self, m):
        f, t = m.wrench.force, m.wrench.torque
        with self.lock:
            self.wrench.append((math.sqrt(f.x ** 2 + f.y ** 2 + f.z ** 2), math.sqrt(t.x ** 2 + t.y ** 2 + t.z ** 2)))

    def _skeleton(self, m):
        js = JOINTS[self.side or "right"]
        with self.lock:
            self.skeletons.append((time.monotonic(), all(m.keypoints[j].valid for j in js)))

    def status(self, node):
        """The latest diagnostic status of `node` (its name contains it), and its values as a dict."""
        with self.lock:
            for name, s in self.diag.items():
                if node in name:
                    return s, {kv.key: kv.value for kv in s.values}
        return None, {}


def check_ft(rec, expected_rate, tolerance):
    s, v = rec.status("ft_driver")
    if s is None:
        return [Check("F/T driver", False, "no diagnostics from ft_driver", "ft_driver streaming",
                      "is walker.launch running with ft_source:=driver? See the ft_driver log.")]
    rate = float(v.get("rate_hz", "nan"))
    status = v.get("status_word", "?")
    lo, hi = expected_rate * (1 - tolerance), expected_rate * (1 + tolerance)
    out = [Check("F/T rate", lo <= rate <= hi, "%.0f records/s" % rate, "%.0f records/s +- %.0f %%" % (expected_rate, 100 * tolerance),
                 "check the sensor's network (ping it, open http://<address>/) and its RDT rate on its "
                 "Communications page; a rate of 0 means no data: %s" % s.message),
           Check("F/T status", status in ("0x00000000",) and s.level == 0, "status word %s (%s)" % (status, v.get("status_bits", "?")),
                 "0x00000000, driver OK",
                 "a set bit names the fault (ATI manual 9610-05 4.8); power-cycle the sensor if it stays")]
    return out


def check_tare(rec, max_force, max_torque):
    with rec.lock:
        w = list(rec.wrench)
    if not w:
        return [Check("tare", False, "no ft/wrench", "the tared wrench on ft/wrench", "is handle_stage running?")]
    f = sum(x for x, _ in w) / len(w)
    t = sum(y for _, y in w) / len(w)
    return [Check("tare", f <= max_force and t <= max_torque, "|F| %.2f N, |T| %.3f N m with no hand" % (f, t),
                  "|F| <= %.1f N, |T| <= %.2f N m" % (max_force, max_torque),
                  "take all hands off the handle, then tare: rosservice call /ft/sensor_tare (the sensor's own "
                  "bias) or /ft/tare (host side); re-run preflight")]


def check_camera(rec, duration, min_rate, min_valid):
    with rec.lock:
        sk = list(rec.skeletons)
    rate = len(sk) / duration
    valid = sum(1 for _, ok in sk if ok) / len(sk) if sk else 0.0
    side = rec.side or "right"
    return [Check("skeletons", rate >= min_rate, "%.1f Hz" % rate, ">= %.0f Hz" % min_rate,
                  "is the person in view (0.8-3 m in front of the camera) and lit? Check the camera's node "
                  "(ZED: body tracking needs the wrapper v3.x with object_detection/od_enabled)"),
            Check("working arm", valid >= min_valid,
                  "%s shoulder, elbow and hip valid in %.0f %% of skeletons" % (side, 100 * valid), ">= %.0f %%" % (100 * min_valid),
                  "the %s arm must be in view: the participant stands behind the walker, facing the camera, "
                  "arms not hidden by the handle bar; check profile/side" % side)]


def check_base(rec, min_battery):
    s, v = rec.status("ranger_base")
    if s is None:
        return [Check("base", False, "no diagnostics from ranger_base", "ranger_base running",
                      "see the ranger_base log; is can0 up (ip -details link show can0)?")]
    mode = v.get("control_mode", "?")
    state = v.get("vehicle_state", "?")
    error = v.get("error_code", "?")
    out = [Check("base mode", mode == "1" and s.level == 0, "control mode %s, vehicle state %s, link %s: %s" % (mode, state, v.get("link", "?"), s.message),
                 "control mode 1 (CAN command), vehicle state 0 (normal)",
                 "switch the remote's SWB to command mode (or switch the remote off), release the base's e-stop, "
                 "and check candump can0 shows 0x211 frames"),
           Check("base errors", error == "0", "error code %s" % error, "0",
                 "the base reports a fault code (model-specific bits; see the base's manual); power-cycle it")]
    b = rec.battery
    if b is None:
        out.append(Check("battery", False, "no base/battery", "a battery report", "the base sends 0x361 when powered; check the CAN link"))
    else:
        pct = 100.0 * b.percentage
        out.append(Check("battery", pct >= min_battery, "%.0f %% (%.1f V)" % (pct, b.voltage), ">= %.0f %%" % min_battery,
                         "charge the base before a session"))
    return out


def check_frames(rospy, tf_buffer, base_frame, timeout):
    try:
        urdf = rospy.get_param("robot_description")
    except KeyError:
        return [Check("tf frames", False, "no robot_description", "the walker's URDF", "start walker.launch")]
    import xml.etree.ElementTree as ET
    links = [l.get("name") for l in ET.fromstring(urdf).iter("link")]
    missing = []
    deadline = time.monotonic() + timeout
    for link in links:
        while True:
            if tf_buffer.can_transform(base_frame, link, rospy.Time(0)):
                break
            if time.monotonic() > deadline:
                missing.append(link)
                break
            time.sleep(0.05)
    return [Check("tf frames", not missing, "%d of %d present%s" % (len(links) - len(missing), len(links),
                                                                     (", missing " + ", ".join(missing)) if missing else ""),
                  "every link of robot_description", "is robot_state_publisher (walker_state_publisher) running?")]


def check_base_timeout(rospy):
    """The base's own command timeout, as base_timeout_check measured it into the walker file (base/...)."""
    t = rospy.get_param("walker/base/command_timeout", None)
    stop = rospy.get_param("walker/base/time_to_stop", None)
    when = rospy.get_param("walker/base/measured", "?")
    if t is None:
        return [Check("base timeout", WARN, "never measured", "the base's own command timeout, measured",
                      "what stops the wheels if this computer freezes is the base's own timeout, which AgileX does "
                      "not document: with the wheels lifted, rosrun fuzzy_walker base_timeout_check --wheels-lifted "
                      "--walker <your walker file>")]
    return [Check("base timeout", None, "%.3f s, stopped %.3f s after the last frame (measured %s)" % (
        float(t), float(stop if stop is not None else float("nan")), when), "a measured value")]


def check_arming(rospy):
    """Each condition safety/arm needs, as the supervisor judges it now (safety/check_arming; it never arms)."""
    from std_srvs.srv import Trigger
    try:
        rospy.wait_for_service("safety/check_arming", 3.0)
        r = rospy.ServiceProxy("safety/check_arming", Trigger)()
    except (rospy.ROSException, rospy.ServiceException) as e:
        return [Check("arm", False, "no safety/check_arming (%s)" % e, "the supervisor's arming conditions",
                      "is safety_supervisor running?")]
    out = []
    for line in r.message.splitlines():
        verdict, _, rest = line.partition(" ")
        name, _, detail = rest.partition(": ")
        ok = verdict == "PASS"
        if name == "tared" and not ok:  # not a blocker: arming tares first (arm --tare, session's s)
            out.append(Check("arm: " + name, WARN, detail, "holds", "arming takes it first, with nobody touching the "
                             "handle (rosrun fuzzy_walker arm --tare; session's s)"))
        else:
            out.append(Check("arm: " + name, ok, detail, "holds", detail))
    return out


def check_safety(rec, camera):
    s = rec.safety
    if s is None:
        return [Check("safety", False, "no safety/state", "the supervisor's state", "is safety_supervisor running?")]
    if s.rule == "disarmed" and s.latched:
        return [Check("safety", False, "disarmed by %s" % s.latched, "not latched",
                      "find and mend the cause, then tare and arm again (rosrun fuzzy_walker arm --tare)")]
    fine = {"ok", "no_hand", "disarmed"} | ({"vision_degraded"} if camera == "none" else set())
    advice = {"estop": "release the e-stop once the walker is safe: rosservice call /safety/release_estop",
              "base_fault": "see the base lines above", "ft_stale": "see the F/T lines above",
              "ft_unhealthy": "see the F/T lines above", "vision_degraded": "see the skeleton lines above",
              "bad_command": "the controllers are not commanding: see the fuzzy_controller log"}.get(s.rule, "")
    return [Check("safety", s.rule in fine, "%s (%s)" % (s.rule, s.reason or "-"), " or ".join(sorted(fine)), advice)]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="preflight", description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=3.0, help="listening time [s] (default 3)")
    ap.add_argument("--ft-rate", type=float, default=None,
                    help="expected F/T record rate [Hz] (default: walker/ft_sensor/rdt_rate from the walker file)")
    ap.add_argument("--camera", choices=("zed", "rgbd", "webcam", "external", "none"), default=None,
                    help="the camera mode walker.launch runs (default: walker/camera_mode)")
    ap.add_argument("--min-battery", type=float, default=20.0, help="[%%] (default 20)")
    a = ap.parse_args(argv)
    if not (0.5 <= a.duration <= 60.0):
        ap.error("--duration must be 0.5-60 s")
    import rosgraph
    if not rosgraph.is_master_online():
        print("FAIL  ROS master     not reachable at %s (expected walker.launch running)\n"
              "      -> start the walker: roslaunch fuzzy_walker walker.launch" % rosgraph.get_master_uri())
        return 2
    import rospy
    import tf2_ros
    rospy.init_node("preflight", anonymous=True, disable_signals=True)
    ft_rate = a.ft_rate if a.ft_rate is not None else float(rospy.get_param("walker/ft_sensor/rdt_rate", 7812.0))
    camera = a.camera or rospy.get_param("walker/camera_mode", "zed")
    tf_buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(tf_buffer)
    rec = Listener(rospy)
    rec.side = rospy.get_param("profile/side", None)
    print("preflight: listening for %.1f s (working arm: %s, camera: %s)" % (a.duration, rec.side or "unknown", camera), flush=True)
    time.sleep(a.duration + 1.2)  # + one diagnostics period, so every driver has reported at least once
    checks = []
    if rec.side not in ("right", "left"):
        checks.append(Check("profile", False, "profile/side = %r" % rec.side, "right or left",
                            "start walker.launch with the participant's profile (profile:=...)"))
    checks += check_ft(rec, ft_rate, 0.10)
    checks += check_tare(rec, 2.0, 0.2)
    if camera != "none":
        checks += check_camera(rec, a.duration + 1.2, 15.0, 0.9)
    checks += check_base(rec, a.min_battery)
    checks += check_base_timeout(rospy)
    checks += check_frames(rospy, tf_buffer, "base_link", 2.0)
    checks += check_safety(rec, camera)
    checks += check_arming(rospy)
    for c in checks:
        print(c.line())
    failed = [c.item for c in checks if c.ok is False]
    print("preflight: %s" % ("READY" if not failed else "NOT READY (%s)" % ", ".join(failed)), flush=True)
    return 1 if failed else 0
