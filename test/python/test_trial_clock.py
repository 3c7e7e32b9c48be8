"""The simulated clock waits for the graph (sim.clock.GraphFollower): it holds while the graph's newest handle
sample is more than its lag behind, gives up after its wait on a stream that stays behind, and follows again
once the stream catches up. Waits are judged against generous bounds: the machine may be busy."""
import threading
import time

from fuzzy_walker.sim import clock

LAG, WAIT = 0.05, 5.0  # [s] the follower's lag (as the trials') and a wait far longer than any stall here
STALL = 0.2  # [s, wall] how long the simulated graph stalls before its stream catches up
TIMER_EARLY = 0.01  # [s] how much earlier than asked a threading.Timer may seem to fire, at the clock's resolution
NO_WAIT = 1.0  # [s, wall] a hold that does not wait returns well within this even on a loaded machine
LOADED = 4.0  # [s, wall] the longest a STALL may take to end on a loaded machine


def test_nothing_to_follow_before_the_first_sample_or_within_the_lag():
    g = clock.GraphFollower(lag=LAG, wait=WAIT)
    t0 = time.monotonic()
    assert not g.hold(10.0)  # no handle sample yet
    g.stamp = 9.96
    assert not g.hold(10.0)  # 40 ms behind: within the lag
    assert time.monotonic() - t0 < NO_WAIT and g.ticks == 0


def test_the_clock_waits_until_the_graph_catches_up():
    g = clock.GraphFollower(lag=LAG, wait=WAIT)
    g.stamp = 9.0  # a second behind: the graph stalled
    threading.Timer(STALL, lambda: setattr(g, "stamp", 9.99)).start()
    t0 = time.monotonic()
    assert g.hold(10.0)
    waited = time.monotonic() - t0
    assert STALL - TIMER_EARLY <= waited < LOADED, waited
    assert (g.ticks, g.lost, g.behind) == (1, 0, False) and g.wall >= STALL - TIMER_EARLY


def test_a_stream_that_stays_behind_is_given_up_until_it_catches_up():
    g = clock.GraphFollower(lag=LAG, wait=STALL)
    g.stamp = 5.0
    t0 = time.monotonic()
    assert g.hold(10.0)
    assert time.monotonic() - t0 >= STALL
    assert g.behind and g.lost == 1
    # given up: the clock runs on without waiting while the stream is still behind
    t0 = time.monotonic()
    assert not g.hold(10.5) and not g.hold(11.0)
    assert time.monotonic() - t0 < STALL and g.lost == 1  # waiting once would take a whole STALL
    # caught up: followed again, and a new stall is waited for
    g.stamp = 10.99
    assert not g.hold(11.0) and not g.behind
    threading.Timer(0.1, lambda: setattr(g, "stamp", 11.5)).start()
    assert g.hold(11.5) and g.ticks == 2 and not g.behind


def test_the_clock_moves_only_once_each_wrench_sent_came_back_as_a_record():
    g = clock.GraphFollower(lag=LAG, wait=WAIT, handover_wait=WAIT)
    g.sent()  # before the stream runs: nothing to hand over
    assert g.sent_count == 0 and not g.handover()
    g.seen_record()  # the records come
    g.sent()
    g.sent()
    threading.Timer(STALL, lambda: (g.seen_record(), g.seen_record())).start()
    t0 = time.monotonic()
    assert g.handover()  # waited for both
    assert STALL - TIMER_EARLY <= time.monotonic() - t0 < LOADED and g.missed == 0
    t0 = time.monotonic()
    assert not g.handover() and time.monotonic() - t0 < NO_WAIT  # nothing outstanding
    # a record lost on the way: given up after the handover wait, counted, and counting starts afresh
    g.handover_wait = STALL
    g.sent()
    t0 = time.monotonic()
    assert g.handover()
    assert STALL <= time.monotonic() - t0 < STALL + LOADED and g.missed == 1
    g.sent()
    g.seen_record()
    assert not g.handover() and g.missed == 1


def test_the_stamp_is_read_from_a_serialised_handle_message():
    import io
    import rospy
    from fuzzy_walker.msg import HandleInput
    m = HandleInput()
    m.header.seq, m.header.stamp = 7, rospy.Time(1234, 567000000)
    m.push_force, m.grip_torque = 12.5, -0.3
    b = io.BytesIO()
    m.serialize(b)
    assert abs(clock.header_stamp(b.getvalue()) - 1234.567) < 1e-9
    # malformed: too short, or nanoseconds past a second; nothing to follow
    assert clock.header_stamp(b.getvalue()[:11]) is None and clock.header_stamp(None) is None
    assert clock.header_stamp(b"\0\0\0\0" + (5).to_bytes(4, "little") + (2 * 10 ** 9).to_bytes(4, "little")) is None
