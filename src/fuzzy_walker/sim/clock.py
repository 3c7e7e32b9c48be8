"""The simulated clock (/clock) the simulated walker graph runs on.

It advances DT per tick, paced to `speed` times real time, and waits for the graph: it does not run more than
GRAPH_LAG [s, simulated] past the newest handle sample the graph has published (ft/handle's stamp), for up to
GRAPH_WAIT [s, wall] per tick. A loaded machine that starves the F/T chain (the simulated sensor, the driver's
thread) then slows the simulation instead of making the supervisor see a stale handle that a real walker, whose
sensor does not wait for the clock, would not see. GRAPH_LAG is well below the freshness limits sim_trial.launch
sets (0.1 s at speed 1). A handle stream that stays behind for GRAPH_WAIT is a fault of the graph, not load: the
clock then runs on, without waiting, until the stream catches up again, so the graph's own reaction shows.

It also hands each step over: the runner publishes the wrench of the coming step before the clock moves to it
(sent()), and the clock moves only once the F/T driver has passed every wrench so far on as a record (ft/raw,
which the driver publishes for every record after the handle stage has taken it; counted, not deserialised),
for up to HANDOVER_WAIT [s, wall]. So the controllers' timers of that step read that step's handle sample
whatever the host's load, instead of the one before it or after it as the race between the runner and the
graph fell (a result that moved with the load). A record lost on the way (the stream's own loss, the sensor
not streaming) is given up on after that wait and counted (`missed`).
"""
import struct
import time

DT = 0.01  # [s] simulated-clock step: 100 Hz ticks drive the 50 Hz timers of the graph
GRAPH_LAG = 0.05  # [s, simulated]
GRAPH_WAIT = 1.0  # [s, wall]
CATCH_UP_LIMIT = 0.5  # [s, wall] behind the pace: the clock gives up catching up and runs as fast as it can
HANDOVER_WAIT = 0.1  # [s, wall] for the F/T driver to pass the runner's wrenches on as records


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

    def __init__(self, lag=None, wait=None, handover_wait=None):
        self.lag = GRAPH_LAG if lag is None else lag
        self.wait = GRAPH_WAIT if wait is None else wait
        self.handover_wait = HANDOVER_WAIT if handover_wait is None else handover_wait
        self.stamp = None
        self.behind = False  # the handle stream stayed behind for `wait`: the clock runs on until it catches up
        self.ticks, self.wall, self.lost = 0, 0.0, 0
        self.sent_count, self.seen = 0, 0  # wrenches published once the records came, records seen since
        self.records = False  # the driver passes records on (ft/raw)
        self.missed = 0  # handovers given up on (a sample lost on the way)

    def sent(self):
        """The runner published a wrench (for the coming step)."""
        if self.records:
            self.sent_count += 1

    def seen_record(self):
        """The F/T driver passed a record on (ft/raw)."""
        if self.records:
            self.seen += 1
        self.records = True

    def handover(self):
        """Before the clock moves: wait until every wrench sent has come back as a record, up to
        handover_wait [s, wall]; then (a lost record) start counting afresh. True when it waited."""
        if self.seen >= self.sent_count or self.behind:
            self.seen = self.sent_count
            return False
        wall0 = time.monotonic()
        while self.seen < self.sent_count:
            if time.monotonic() - wall0 > self.handover_wait:
                self.missed += 1
                break
            time.sleep(0.0002)
        self.seen = self.sent_count
        self.wall += time.monotonic() - wall0
        return True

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
        # ft/raw only counted (the handover); subscribing makes the driver publish it for every record
        rospy.Subscriber("ft/raw", rospy.AnyMsg, lambda _: self.graph.seen_record(), queue_size=100, tcp_nodelay=True)
        self.t = start
        self.sync_wall, self.sync_sim = time.monotonic(), self.t

    def _handle_stamp(self, raw):
        stamp = header_stamp(getattr(raw, "_buff", None))
        if stamp is not None:
            self.graph.stamp = stamp

    def tick(self):
        """Wait for the graph if it is behind or has not taken the step's wrench yet, advance by DT, publish, and
        keep to the pace."""
        self.graph.handover()  # short: within the pace (a long wait is hold's, which restarts it)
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
