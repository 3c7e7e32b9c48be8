"""The tools' side of a running walker graph (walker.launch, or sim_trial.launch in the simulation): what they
set there and what they watch. The simulated trials and the participant sessions drive the graph through these
functions only, so both switch a law, load a profile or check readiness the same way.

- reconfigure: parameters through dynamic_reconfigure, read back;
- arm, disarm: the safety supervisor's arming (fuzzy_walker.arm: tare with nobody on the handle, then arm);
- reset_adaptation: the fuzzy controller's learnt offset back to its calibration (a std_srvs/Trigger service);
- run_preflight: `preflight` against the graph;
- WalkerMonitor: the newest health, safety, abduction, controller and odometry, for a tool on the wall clock.
"""
import shlex
import subprocess
import threading
import time

SERVICE_TIMEOUT = 30.0  # [s, wall] for a node's service or reconfigure server to appear
STATUS_WIDTH = 79  # the status line fits an 80-column terminal without wrapping


def reconfigure(params, node="fuzzy_controller", timeout=SERVICE_TIMEOUT):
    """Set `params` on `node` and check the configuration in force afterwards has them; RuntimeError naming
    what the node refused (a value outside its cfg range is clamped by the server, so it shows here)."""
    import dynamic_reconfigure.client
    client = dynamic_reconfigure.client.Client(node, timeout=timeout)
    try:
        got = client.update_configuration(params)  # the configuration in force after the call
    finally:
        client.close()
    bad = {k: (v, got.get(k)) for k, v in params.items()
           if (got.get(k) is None or abs(got.get(k) - v) > 1e-6 if isinstance(v, float) else got.get(k) != v)}
    if bad:
        raise RuntimeError("%s refused parameters %s (asked, in force)" % (node, bad))
    return got


def trigger(service, timeout=SERVICE_TIMEOUT):
    """Call the std_srvs/Trigger `service` once it is there; RuntimeError with its message when it fails."""
    import rospy
    from std_srvs.srv import Trigger
    rospy.wait_for_service(service, timeout=timeout)
    answer = rospy.ServiceProxy(service, Trigger)()
    if not answer.success:
        raise RuntimeError("%s failed: %s" % (service, answer.message))


def arm(tare=True, wait=10.0, pause=None):
    """Tare (nobody may touch the handle) and arm the walker, retried for `wait` seconds [wall] with `pause()`
    between the attempts; RuntimeError with every arming condition that failed when it will not arm."""
    from fuzzy_walker import arm as arming
    ok, msg = arming.arm(tare=tare, wait=wait, say=lambda m: None, pause=pause)
    if not ok:
        raise RuntimeError("the walker would not arm: %s" % msg)
    return msg


def disarm():
    """Disarm the walker (it stops, and stays still until armed again); RuntimeError when the supervisor does not
    answer."""
    from fuzzy_walker import arm as arming
    ok, msg = arming.disarm()
    if not ok:
        raise RuntimeError("the walker could not be disarmed: %s" % msg)
    return msg


def reset_adaptation():
    """The fuzzy controller's abduction terms back to its calibration (FuzzyController reset_adaptation)."""
    trigger("fuzzy_controller/reset_adaptation")


def run_preflight(args=""):
    """`preflight` with `args` (one string, shell words) against the graph; (passed, its output)."""
    argv = ["rosrun", "fuzzy_walker", "preflight"] + shlex.split(args)
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode == 0, p.stdout


class WalkerMonitor:
    """The newest value of each of the graph's health, safety, abduction, controller and odometry topics, kept
    with its arrival time (wall clock), so a value that stopped coming reads as unknown."""

    def __init__(self):
        import rospy
        from fuzzy_walker.msg import Abduction, ControllerState, SafetyState
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import BatteryState
        from std_msgs.msg import Bool
        self.lock = threading.Lock()
        self.state = {}
        self.side = "?"  # the working arm the status line shows
        self.trial_start = None  # [s, monotonic] while a trial is recorded: the status line shows its time

        def keep(key, value):
            with self.lock:
                self.state[key] = (time.monotonic(), value)
        rospy.Subscriber("ft/healthy", Bool, lambda m: keep("ft", m.data), queue_size=2)
        rospy.Subscriber("base/healthy", Bool, lambda m: keep("base", m.data), queue_size=2)
        rospy.Subscriber("intent/abduction", Abduction, lambda m: keep("abduction", m), queue_size=5)
        rospy.Subscriber("safety/state", SafetyState, lambda m: keep("safety", m), queue_size=5)
        rospy.Subscriber("controller/state", ControllerState, lambda m: keep("controller", m.controller), queue_size=5)
        rospy.Subscriber("base/battery", BatteryState, lambda m: keep("battery", m.voltage), queue_size=2)
        rospy.Subscriber("base/odom", Odometry, lambda m: keep("odom", (m.twist.twist.linear.x, m.twist.twist.angular.z)),
                         queue_size=5)

    def get(self, key, max_age=1.0):
        """The newest value of `key`, or None when there is none from the last max_age seconds (wall clock)."""
        with self.lock:
            got = self.state.get(key)
        return got[1] if got and time.monotonic() - got[0] <= max_age else None

    def status(self):
        """One line of at most STATUS_WIDTH characters for the experimenter: arming or e-stop, the safety rule in
        force (when it says more), the base's speed, the battery, F/T and camera health, the time into the trial
        (or the rest) and the working side."""
        def flag(v):
            return "?" if v is None else ("ok" if v else "FAIL")
        a = self.get("abduction")
        cam = "?" if a is None else ("ok" if a.valid else "noarm")
        s = self.get("safety")
        arm = "?" if s is None else ("ESTOP" if s.estop else ("ARMED" if s.armed else "disarmed"))
        rule = "" if s is None or s.rule == arm.lower() else " " + s.rule[:16]
        odom, volts = self.get("odom"), self.get("battery", 5.0)
        t = "-" if self.trial_start is None else "%ds" % min(9999, time.monotonic() - self.trial_start)
        line = "%s%s %sm/s %sV FT:%s cam:%s t:%s side:%s" % (
            arm, rule, "%+.2f" % odom[0] if odom else "?", "%.1f" % volts if volts else "?", flag(self.get("ft")),
            cam, t, self.side)
        return line[:STATUS_WIDTH]

    def wait_moving(self, timeout=120.0, speed=0.2):
        """Until the base moves forward faster than `speed` [m/s]; False on timeout (wall clock)."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            o = self.get("odom", 0.5)
            if o is not None and o[0] > speed:
                return True
            time.sleep(0.02)
        return False

    def wait_idle(self, timeout=300.0, still_for=1.0):
        """Until the walker has moved and then stood still for still_for seconds (wall clock); False on timeout."""
        t0, moved, still_since = time.monotonic(), False, None
        while time.monotonic() - t0 < timeout:
            o = self.get("odom", 0.5)
            if o is not None:
                if abs(o[0]) > 0.05:
                    moved, still_since = True, None
                elif moved and abs(o[0]) < 0.01 and abs(o[1]) < 0.02:
                    still_since = still_since or time.monotonic()
                    if time.monotonic() - still_since >= still_for:
                        return True
            time.sleep(0.05)
        return False

    def wait_controller(self, name, timeout=10.0):
        """Until controller/state says the law `name` (admittance | fuzzy) is in force; False on timeout."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if self.get("controller", 0.5) == name:
                return True
            time.sleep(0.05)
        return False


def use_controller(params, law, monitor):
    """Put the controller configuration `params` in force on the fuzzy controller and wait until the graph
    reports the law `law` (admittance | fuzzy) in force; RuntimeError when it does not."""
    reconfigure(params)
    if not monitor.wait_controller(law):
        raise RuntimeError("the controller in force is %r, not %s, after the switch" % (monitor.get("controller"), law))
