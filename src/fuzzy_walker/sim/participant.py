"""The simulated walker as a session's participant: the whole walker graph on simulated hardware
(sim_trial.launch, as the trials use it) under its own master and clock, and one virtual user who stands
behind the walker and walks a course whenever the session marks a trial's start (session/event), with the
behaviour the trial's controller asks of it. So `session` can be run, and tested, without a person.
When the session marks a stop (its stop keys), the user keeps pushing for REACTION [s, simulated], as a person
does before noticing, then lets go and stands: the walker must have stopped by the disarm alone meanwhile.

  rosrun fuzzy_walker sim_participant --user 5 [--speed 2] [--seed 1] --out DIR

It writes DIR/master_uri once the graph is ready (point ROS_MASTER_URI there to run `session` against it) and
runs until SIGINT or SIGTERM, which stop the graph it started.
"""
import argparse
import collections
import json
import os
import sys
import time

from fuzzy_walker import graph
from fuzzy_walker.runfolder import write_atomic
from fuzzy_walker.sim.world import SimWorld

REACTION = 2.0  # [s, simulated] the user pushes on after a stop mark before letting go


class Stopped(Exception):
    """The session said stop during the walk: the user lets go."""


class StoppableWorld(SimWorld):
    """The simulated world, whose walk ends REACTION after a stop mark (the user letting go)."""
    walking = False
    stop_at = None  # [s, simulated] when the user lets go

    def advance(self):
        super().advance()
        if self.walking and self.stop_at is not None and self.t >= self.stop_at:
            self.walking, self.stop_at = False, None
            raise Stopped()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="sim_participant", description=__doc__.split("\n\n")[0])
    ap.add_argument("--user", type=int, default=5, help="the paper's user 1-5 the virtual participant is")
    ap.add_argument("--speed", type=float, default=2.0, help="simulated seconds per wall second (default 2)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True, help="folder for the logs and the master_uri file")
    a = ap.parse_args(argv)
    if a.user not in (1, 2, 3, 4, 5) or not 0.1 <= a.speed <= 10.0:
        ap.error("--user is 1-5 and --speed 0.1-10")
    graph.interrupt_on_signals()
    logs = os.path.join(os.path.abspath(a.out), "logs")
    os.makedirs(logs, exist_ok=True)
    launch = graph.start_sim_graph(logs, a.speed)
    try:
        if not graph.wait_master():
            print("sim_participant: no ROS master came up (see %s)" % logs, flush=True)
            return 1
        world = StoppableWorld(a.seed, a.speed)
        if not world.wait_ready():
            return 1
        import rospy
        from std_msgs.msg import String
        starts = collections.deque()

        def event(m):
            try:
                e = json.loads(m.data)
            except ValueError:
                return
            if e.get("event") == "start" and e.get("task") in ("S", "SL", "SR"):
                starts.append(e)
            elif e.get("event") == "stop" and world.walking and world.stop_at is None:
                world.stop_at = world.t + REACTION
        rospy.Subscriber("session/event", String, event, queue_size=10)
        world.meet(a.user)
        write_atomic(os.path.join(a.out, "master_uri"), os.environ["ROS_MASTER_URI"])
        print("sim_participant: user %d ready at %s" % (a.user, os.environ["ROS_MASTER_URI"]), flush=True)
        seen = set()
        while launch.alive():
            world.stand()
            if starts:
                e = starts.popleft()
                key = (e.get("session"), e.get("stamp"))  # one start mark per attempt of a session
                if key in seen:  # a start mark of a trial already walked (sent again)
                    continue
                seen.add(key)
                ctrl = "CC" if e.get("controller") == "CC" else "PC"
                t0 = time.monotonic()
                world.walking, world.stop_at = True, None
                try:
                    res = world.run_trial(a.user, e["task"], int(e.get("repetition", 1)), ctrl)
                except Stopped:
                    print("sim_participant: stopped %s rep %s as %s when the session said stop, %.1f s wall" % (
                        e["task"], e.get("repetition"), ctrl, time.monotonic() - t0), flush=True)
                    continue
                finally:
                    world.walking = False
                print("sim_participant: walked %s rep %s as %s: %s in %.1f s wall" % (
                    e["task"], e.get("repetition"), ctrl, "finished" if res["completed"] else "not finished",
                    time.monotonic() - t0), flush=True)
        print("sim_participant: the graph stopped", flush=True)
        return 1
    except KeyboardInterrupt:
        return 0
    finally:
        launch.stop()


if __name__ == "__main__":
    sys.exit(main())
