"""Arm or disarm the walker through the safety supervisor's services, as a person does before a participant walks.

  rosrun fuzzy_walker arm [--tare] [--enable-base] [--wait SECONDS]
  rosrun fuzzy_walker arm --disarm

--tare first takes the host tare (ft/tare: nobody may touch the handle), --enable-base first asks the base for CAN
command mode again after its remote took over (base/enable_can_mode), then safety/arm. The answer names every
arming condition that fails; --wait retries until the walker is armed or the time has passed (the graph still
coming up). Exit status: 0 armed (or disarmed), 1 refused, 2 no graph.
"""
import argparse
import sys
import time


def call(name, timeout):
    """Calls the std_srvs/Trigger service `name`: (success, message); (False, why) when it is not there."""
    import rospy
    from std_srvs.srv import Trigger
    try:
        rospy.wait_for_service(name, timeout)
        r = rospy.ServiceProxy(name, Trigger)()
        return r.success, r.message
    except (rospy.ROSException, rospy.ServiceException) as e:
        return False, "%s: %s" % (name, e)


def arm(tare=False, enable_base=False, wait=0.0, say=print, pause=None):
    """Tare (optionally), re-enable the base (optionally) and arm; retried for `wait` seconds [wall], with
    `pause()` between the attempts (default: half a second; the simulated trials run their clock instead, so the
    graph sees the tare). (armed, message)."""
    deadline = time.monotonic() + max(0.0, wait)
    while True:
        ok, msg = True, ""
        if tare:
            ok, msg = call("ft/tare", 5.0)
            if not ok:
                msg = "tare refused: " + msg
        if ok and enable_base:
            call("base/enable_can_mode", 5.0)  # refused while the remote has the base: arming then says why
        if ok:
            ok, msg = call("safety/arm", 5.0)
        if ok or time.monotonic() >= deadline:
            return ok, msg
        say("arm: %s; retrying" % msg)
        (pause or (lambda: time.sleep(0.5)))()


def disarm():
    """safety/disarm: the walker stops under the supervisor's deceleration and stays still until armed again.
    (done, message)."""
    return call("safety/disarm", 5.0)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="arm", description=__doc__.split("\n\n")[0])
    ap.add_argument("--tare", action="store_true", help="take the host tare first (nobody touching the handle)")
    ap.add_argument("--enable-base", action="store_true",
                    help="ask the base for CAN command mode first (after its remote took over and handed back)")
    ap.add_argument("--wait", type=float, default=0.0, help="retry for up to this long [s] (default 0: once)")
    ap.add_argument("--disarm", action="store_true", help="disarm instead")
    a = ap.parse_args(argv)
    if not 0.0 <= a.wait <= 600.0:
        ap.error("--wait is 0-600 s")
    import rosgraph
    if not rosgraph.is_master_online():
        print("arm: no ROS master at %s: start the walker first" % rosgraph.get_master_uri())
        return 2
    import rospy
    rospy.init_node("arm", anonymous=True, disable_signals=True)
    if a.disarm:
        ok, msg = disarm()
        print("arm: %s" % msg)
        return 0 if ok else 2
    ok, msg = arm(a.tare, a.enable_base, a.wait)
    print("arm: %s" % msg.replace("; ", "\n  "))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
