"""The simulated clock (/clock) the simulated walker graph runs on.

It advances DT per tick, paced to `speed` times real time, and waits for the graph: it does not run more than
GRAPH_LAG [s, simulated] past the newest handle sample the graph has published (ft/handle's stamp), for up to
GRAPH_WAIT [s, wall] per tick. A loaded machine that starves the F/T chain (the simulated sensor, the driver's
thread) then slows the simulation instead of making the supervisor see a stale handle that a real walker, whose
sensor does not wait for the clock, would not see. GRAPH_LAG is well below the freshness limits sim_trial.launch
sets (0.1 s at speed 1). A handle stream that stays behind for GRAPH_WAIT is a fault of the graph, not load: the
clock then runs on, without waiting, until the stream catches up again, so the graph's own reaction shows.
"""
import struct
import time

DT = 0.01  # [s] simulated-clock step: 100 Hz ticks drive the 50 Hz timers of the graph
GRAPH_LAG = 0.05  # [s, simulated]
GRAPH_WAIT = 1.0  # [s, wall]
CATCH_UP_LIMIT = 0.5  # [s, wall] behind the pace: the clock gives up catching up and runs as fast as it can


def log(msg):
    print(msg, flush=True)


def header_stamp(buff):
    """The stamp [s] of a serialised message that starts with a std_msgs/Header (seq, stamp.secs, stamp.nsecs,
    little-endian uint32), or None for a buffer too short to hold one or nanoseconds past a second."""
    if buff is None or len(buff) < 12:
        return None
    _, secs, nsecs = struct.unpack_from("<III", buff, 0)
    return secs + 1e-9 * nsecs if nsecs < 1000000000 else None


class GraphFollower:
    """Holds the simulated clock for the graph (see GRAPH_LAG). `stamp` [s, simulated] is the newest handle
    sample the graph has published; ticks, wall [s] and lost count the waits, their total and the give-ups."""

    def __init__(self, lag=None, wait=None):
        self.lag = GRAPH_LAG if lag is None else lag
        self.wait = GRAPH_WAIT if wait is None else wait
        self.stamp = None
        self.behind = False  # the handle stream stayed behind for `wait`: the clock runs on until it catches up
        self.ticks, self.wall, self.lost = 0, 0.0, 0

    def hold(self, t):
        """Before the clock moves on from t [s, simulated]: wait while the graph is more than `lag` behind, up to
        `wait` [s, wall]. True when it waited."""
        if self.stamp is None:
            return False  # no stream yet: nothing to follow
        if self.behind:
            if t - self.stamp <= self.lag:
                self.behind = False
                log("trial: the graph's handle samples caught up with the clock at t=%.2f s" % t)
            return False
        if t - self.stamp <= self.lag:
            return False
        wall0 = time.monotonic()
        while t - self.stamp > self.lag:
            if time.monotonic() - wall0 > self.wait:
                self.behind = True
                self.lost += 1
                log("trial: the graph's handle samples are %.2f s behind the clock at t=%.2f s after a %.1f s wait; "
                    "the clock runs on" % (t - self.stamp, t, self.wait))
                break
            time.sleep(0.0005)
        self.ticks += 1
        self.wall += time.monotonic() - wall0
        return True


class SimClock:
    """/clock at t [s, simulated], from `start`, advanced by tick(). Needs rospy's node initialised."""

    def __init__(self, speed, start=1.0):
        import rospy
        from rosgraph_msgs.msg import Clock
        self.rospy, self.Clock = rospy, Clock
        self.speed = speed
        # synchronous (queue_size None): a queued publisher hands every message to a writer thread, and that GIL
        # hand-over a few hundred times per simulated second limits the clock rate
        self.pub = rospy.Publisher("/clock", Clock, queue_size=None)
        self.graph = GraphFollower()
        # ft/handle at its 100 Hz as raw bytes: the header's stamp is all the clock needs (no deserialising)
        rospy.Subscriber("ft/handle", rospy.AnyMsg, self._handle_stamp, queue_size=1, tcp_nodelay=True)
        self.t = start
        self.sync_wall, self.sync_sim = time.monotonic(), self.t

    def _handle_stamp(self, raw):
        stamp = header_stamp(getattr(raw, "_buff", None))
        if stamp is not None:
            self.graph.stamp = stamp

    def tick(self):
        """Wait for the graph if it is behind, advance by DT, publish, and keep to the pace."""
        if self.graph.hold(self.t):
            self.sync_wall, self.sync_sim = time.monotonic(), self.t  # the pace restarts here: no rush to make up the wait
        self.t += DT
        msg = self.Clock()
        msg.clock = self.rospy.Time.from_sec(self.t)
        self.pub.publish(msg)
        target = self.sync_wall + (self.t - self.sync_sim) / self.speed
        now = time.monotonic()
        if target > now:
            time.sleep(target - now)
        elif now - target > CATCH_UP_LIMIT:  # cannot keep up: run as fast as possible from here
            self.sync_wall, self.sync_sim = now, self.t
