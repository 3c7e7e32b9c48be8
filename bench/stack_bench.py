#!/usr/bin/env python3
"""Whole-stack benchmark: sensor-to-command latency, command age at the base, CPU and RSS of the graph.

The walker graph (walker.launch, inputs external, ranger_base on the unix wire to the simulated base) runs on
its own ROS master with the simulated Axia80 streaming real-time RDT at 1 kHz (one record per UDP packet) into the
FtDriver nodelet, a 30 Hz BODY_18 skeleton from this script, and the RangerBase nodelet writing 0x111 at
50 Hz. The simulators run at nice 10, below the stack, so that on two shared cores their own stalls disturb
the stack's figures less: the simulated sensor, and the simulated base in a process of its own on the unix wire
(io::UnixWireBus, one datagram per frame as on SocketCAN), so that neither is counted with the stack. This
script (the skeleton source and the meter) lowers itself to nice 10 too once it has started the graph: its
figures are the stack's own stamps and clock readings, so it need not compete with the stack for a core. Each
configuration of CONFIGS runs in turn:
- old: the F/T path before issue 18, HandleStage on ft/raw with ft/handle for every sample;
- driver: the handle stage in FtDriver's receive thread (where walker.launch puts it), every sample;
- driver_100: the same, ft/handle at 100 Hz as the mean of the samples in between (walker.launch's default),
  with FtDriver ~coalesce (about four socket reads per ft/handle window);
- driver_100_nocoalesce: the same with a socket read per datagram (~coalesce false, as before);
- driver_100_free: the same with ranger_base's send tick free-running (~phase_lock false; every other
  configuration has the lock, ranger_base's default);
- driver_100_own_threads: the same with a control thread of its own for each controller and the supervisor,
  the base's commands on its send thread (walker.launch control_thread:="", as before the shared fw_control):
  three thread wake-ups per command instead of one;
- driver_100 standalone: every nodelet in a process of its own (ranger_base stays in the manager);
- driver_100_rt: the default with walker.launch realtime_priority:=20 (SCHED_FIFO for the manager, the F/T
  receive thread one above; at normal priority, with realtime_exec's warning, where that is not permitted).
Beside each configuration, over the same windows, runs the floor (Floor): bench/ft_relay, the same F/T-to-CAN
work without ROS, on a simulated sensor and base of its own (namespace floor/, the same settings), so that the
stack and the floor see the same host at the same moments and their ratio is the stack's own.

RangerBase publishes base/command_timing (~publish_timing) for every 0x111 frame. A command's stamp is the
stamp of the newest F/T sample behind it: the driver's RDT sample time, i.e. the moment the packet left the
simulated sensor plus the smallest loopback delay seen (microseconds). So, per command:
- path A = received by ranger_base - stamp  (RDT packet -> command ready at the CAN output nodelet);
- path B = first 0x111 frame carrying it written - stamp  (-> CAN frame written);
- command age = every frame's write time - stamp;
and, from a probe window after the main one, joined with FtDriver's ft/receipts (the ROS time each sample's
datagram was read; built only while subscribed, so the main window does not pay for it):
- processing = received by ranger_base - datagram read by FtDriver  (the stack's own work, without the
  simulator's jitter and the loopback);
- base hop = first frame written - received by ranger_base;
- delivery = datagram read by FtDriver - stamp  (the simulated sensor's sending, the loopback, the wake-up of
  the receive thread: what the stamp carries that is not the stack's processing).
CPU is the graph processes' user+system time over the main window, in % of one core; RSS is sampled every 5 s;
wake-ups per thread are voluntary context switches over the main window (/proc/PID/task/TID/status).

Usage: bench/stack_bench.py [--seconds 60] [--json FILE]     (run from scripts/bench.sh)
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))

LAUNCH = """<launch>
  <node pkg="fuzzy_walker" type="sim_ft_sensor" name="sim_ft_sensor" launch-prefix="nice -n 10">
    <param name="rate" value="1000"/><param name="records_per_packet" value="1"/>
    <param name="port" value="{rdt}"/><param name="http_port" value="{http}"/>
    <rosparam param="wrench">[15.0, 0.0, 0.0, 0.0, 0.0, 0.3]</rosparam>
  </node>
  <!-- walker.launch's arguments, and the graph's knobs (launch/include/walker_graph.launch) it passes on -->
  <arg name="camera" value="external"/><arg name="controller" value="fuzzy"/>
  <arg name="ft_address" value="127.0.0.1"/><arg name="ft_port" value="{rdt}"/>
  <arg name="ft_calibration_url" value="http://127.0.0.1:{http}/netftcalapi.xml"/>
  <arg name="ft_handle_rate" value="{handle_rate}"/><arg name="realtime_priority" value="{realtime_priority}"/>
  <arg name="base_interface" value="unix"/><arg name="unix_wire" value="{wire}"/>
  <arg name="standalone" value="{standalone}"/><arg name="ft_handle_in_driver" value="{in_driver}"/>
  <arg name="ft_coalesce" value="{coalesce}"/><arg name="control_thread" value="{control_thread}"/>
  <include file="$(find fuzzy_walker)/launch/walker.launch" pass_all_args="true"/>
  <node pkg="nodelet" type="nodelet" name="sim_base" args="standalone fuzzy_walker/SimRangerBase" launch-prefix="nice -n 10">
    <param name="interface" value="unix"/><param name="unix_wire" value="{wire}"/>
  </node>
  <param name="ranger_base/publish_timing" value="true"/>
  <param name="ranger_base/phase_lock" value="{phase_lock}"/>
  <!-- the floor beside the stack (Floor): the same two simulators on the same settings, for bench/ft_relay -->
  <group ns="floor">
    <node pkg="fuzzy_walker" type="sim_ft_sensor" name="sim_ft_sensor" launch-prefix="nice -n 10">
      <param name="rate" value="1000"/><param name="records_per_packet" value="1"/>
      <param name="port" value="{floor_rdt}"/><param name="http_port" value="{floor_http}"/>
      <rosparam param="wrench">[15.0, 0.0, 0.0, 0.0, 0.0, 0.3]</rosparam>
    </node>
    <node pkg="nodelet" type="nodelet" name="sim_base" args="standalone fuzzy_walker/SimRangerBase" launch-prefix="nice -n 10">
      <param name="interface" value="unix"/><param name="unix_wire" value="{floor_wire}"/>
    </node>
  </group>
</launch>"""


def descendants(pid):
    """PIDs of every process below pid (from /proc), without pid itself."""
    children = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                ppid = int(open("/proc/%s/stat" % d).read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def cmdline(pid):
    try:
        return open("/proc/%d/cmdline" % pid, "rb").read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def cpu_ticks(pid):
    f = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()
    return int(f[11]) + int(f[12])  # utime + stime


def sched_policy(pid):
    """The process's scheduling policy (/proc/PID/stat field 41): 0 normal, 1 SCHED_FIFO."""
    return int(open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()[38])


def thread_counters(pids):
    """Per thread of pids: (pid, tid) -> [name, voluntary + involuntary context switches, voluntary, utime+stime
    ticks]. A voluntary switch is the thread blocking (poll, futex, sleep): each is one wake-up later."""
    out = {}
    for p in pids:
        try:
            tids = os.listdir("/proc/%d/task" % p)
        except OSError:
            continue
        for t in tids:
            d = "/proc/%d/task/%s/" % (p, t)
            try:
                st = {k: v.strip() for k, v in (ln.split(":", 1) for ln in open(d + "status") if ":" in ln)}
                f = open(d + "stat").read().rsplit(")", 1)[1].split()
                vol, inv = int(st["voluntary_ctxt_switches"]), int(st["nonvoluntary_ctxt_switches"])
                out[(p, int(t))] = [st["Name"], vol + inv, vol, int(f[11]) + int(f[12])]
            except (OSError, KeyError, ValueError, IndexError):
                continue
    return out


def thread_rates(before, after, wall):
    """Threads alive over the whole window, busiest first: name, tid, wake-ups/s (voluntary switches), all
    switches/s, CPU [% of one core]."""
    tck = os.sysconf("SC_CLK_TCK")
    rows = []
    for k, a in after.items():
        b = before.get(k)
        if b is None or b[0] != a[0]:
            continue
        rows.append({"name": a[0], "pid": k[0], "tid": k[1], "wakeups_per_s": (a[2] - b[2]) / wall,
                     "switches_per_s": (a[1] - b[1]) / wall, "cpu_percent": (a[3] - b[3]) / tck / wall * 100.0})
    rows.sort(key=lambda r: -r["wakeups_per_s"])
    return rows


def steal_seconds():
    """The host's steal time since boot [s], all cores (/proc/stat): time its hypervisor gave to others."""
    f = open("/proc/stat").readline().split()
    return int(f[8]) / os.sysconf("SC_CLK_TCK") if len(f) > 8 else 0.0


def rss_kb(pid):
    for line in open("/proc/%d/status" % pid):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def graph_pids(launch_pid):
    """The walker stack's processes: the nodelet manager(s) and the standalone nodelets. Not counted: the
    simulators (the simulated base is a standalone nodelet, named sim_base), roslaunch, the master, this script,
    and the idle `nodelet load` clients roslaunch keeps alive for each nodelet in a manager."""
    out = []
    for p in descendants(launch_pid):
        c = cmdline(p).split()
        if len(c) >= 2 and c[0].endswith("nodelet") and c[1] in ("manager", "standalone") and \
                "__name:=sim_base" not in c:
            out.append(p)
    return out


# name -> (every nodelet in its own process, handle stage in FtDriver's thread, ft/handle rate [Hz] (0: every
# sample), ranger_base ~phase_lock[, walker.launch realtime_priority: SCHED_FIFO for the manager, 0 by default[,
# FtDriver ~coalesce, walker.launch's default true[, walker.launch control_thread, fw_control by default]]])
CONFIGS = {"old": (False, False, 0.0, True), "driver": (False, True, 0.0, True),
           "driver_100": (False, True, 100.0, True), "driver_100_nocoalesce": (False, True, 100.0, True, 0, False),
           "driver_100_free": (False, True, 100.0, False),
           "driver_100_own_threads": (False, True, 100.0, True, 0, True, ""),
           "driver_100_standalone": (True, True, 100.0, True),
           "driver_100_rt": (False, True, 100.0, True, 20)}
BENCH_WRENCH = [15.0, 0.0, 0.0, 0.0, 0.0, 0.3]  # [N, N m] the simulated sensors' wrench (LAUNCH)
# Standalone right after the default: the one ratio between two runs compares windows two minutes apart, not a
# quarter of an hour of a shared host's changing load (the floor runs beside every configuration).
ORDER = ["driver_100", "driver_100_standalone", "old", "driver", "driver_100_nocoalesce", "driver_100_free",
         "driver_100_own_threads", "driver_100_rt"]
PROBE_SECONDS = 30.0  # 1,500 commands: a p99 from the 15th-worst, not the 8th (it moved by half between runs at 15 s)


def run_config(standalone, in_driver, handle_rate, phase_lock, realtime_priority=0, coalesce=True,
               control_thread="fw_control", seconds=60.0, log=None):
    from fuzzy_walker.graph import free_port
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    os.environ["ROS_MASTER_URI"] = env["ROS_MASTER_URI"]
    floor = Floor(free_port(socket.SOCK_DGRAM), free_port(), "bench_floor_%d_%d" % (os.getpid(), port), log)
    with tempfile.NamedTemporaryFile("w", suffix=".launch", delete=False) as f:
        f.write(LAUNCH.format(floor_rdt=floor.rdt, floor_http=floor.http, floor_wire=floor.wire,
                              rdt=free_port(socket.SOCK_DGRAM), http=free_port(),
                              standalone="true" if standalone else "false", handle_rate=handle_rate,
                              in_driver="true" if in_driver else "false",
                              phase_lock="true" if phase_lock else "false",
                              realtime_priority=realtime_priority, coalesce="true" if coalesce else "false",
                              control_thread=control_thread,
                              wire="bench_%d_%d" % (os.getpid(), port)))  # abstract names are machine-wide
        launch_file = f.name
    proc = subprocess.Popen(["roslaunch", "--port", str(port), launch_file], env=env, stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)
    try:
        floor.start()
        res = measure(proc, seconds, floor)
        res["floor"] = floor.finish()
        return res
    finally:
        floor.kill()
        os.killpg(proc.pid, signal.SIGINT)  # roslaunch's session: everything it started, nothing else
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        os.unlink(launch_file)


def below_the_stack():
    """This script (the skeleton source and the meter) at nice 10 like the simulators, every thread of it: Linux
    keeps a nice value per thread, and threads made later inherit their creator's. Its figures are the stack's
    own stamps and clock readings, so its wake-ups need not compete with the stack's."""
    for tid in os.listdir("/proc/self/task"):
        try:
            os.setpriority(os.PRIO_PROCESS, int(tid), max(os.getpriority(os.PRIO_PROCESS, int(tid)), 10))
        except (ProcessLookupError, PermissionError):
            pass  # a thread that ended meanwhile


def measure(proc, seconds, floor):
    import rosgraph
    import rospy
    from fuzzy_walker.msg import CommandTiming, SampleReceipts, Skeleton
    from fuzzy_walker.sim.skeleton import body18, skeleton_message

    t0 = time.monotonic()
    while not rosgraph.is_master_online():
        if time.monotonic() - t0 > 30:
            raise RuntimeError("no ROS master")
        time.sleep(0.2)
    rospy.init_node("stack_bench", anonymous=True, disable_signals=True)
    skel_pub = rospy.Publisher("body/skeleton_raw", Skeleton, queue_size=5)
    timings = []
    rospy.Subscriber("base/command_timing", CommandTiming, lambda m: timings.append(m), queue_size=200)
    joints = body18(27.0)

    def skeleton(_):
        skel_pub.publish(skeleton_message(joints, rospy.Time.now(), "base_link"))

    timer = rospy.Timer(rospy.Duration(1.0 / 30.0), skeleton)
    below_the_stack()
    arm_stack()
    # warm up: the driver fetches calibration, the base enters CAN mode, the walker starts moving
    deadline = time.monotonic() + 40.0
    while time.monotonic() < deadline and not [t for t in timings if t.arrival_latency < 0.05]:
        time.sleep(0.2)
    time.sleep(3.0)
    pids = graph_pids(proc.pid)
    timings.clear()
    c0 = {p: cpu_ticks(p) for p in pids}
    th0 = thread_counters(pids)
    steal0 = steal_seconds()
    floor.begin_main()
    w0 = time.monotonic()
    rss = [(0.0, sum(rss_kb(p) for p in pids))]
    while time.monotonic() - w0 < seconds:
        time.sleep(5.0)
        rss.append((time.monotonic() - w0, sum(rss_kb(p) for p in pids)))
    wall = time.monotonic() - w0
    cpu = sum(cpu_ticks(p) - c0[p] for p in pids) / os.sysconf("SC_CLK_TCK") / wall * 100.0
    threads = thread_rates(th0, thread_counters(pids), wall)
    floor.end_main()
    steal = steal_seconds() - steal0
    frames = list(timings)
    # probe window: the datagram times of every sample, to take the stack's own processing apart
    receipts = {}
    probe = rospy.Subscriber("ft/receipts", SampleReceipts,
                             lambda m: receipts.update((s.to_nsec(), r.to_sec()) for s, r in zip(m.stamps, m.received)),
                             queue_size=50, tcp_nodelay=True)
    time.sleep(2.0)
    timings.clear()
    floor.begin_probe()
    time.sleep(PROBE_SECONDS)
    floor.end_probe()
    probed = list(timings)
    time.sleep(1.0)  # the batch holding the window's last commands (out at most 0.5 s later)
    probe.unregister()
    timer.shutdown()
    rospy.signal_shutdown("done")
    processing, base_hop, delivery = [], [], []
    for t in probed:
        if t.first_frame:
            base_hop.append(t.frame_age - t.arrival_latency)
            got = receipts.get(t.header.stamp.to_nsec())
            if got is not None:
                processing.append(t.header.stamp.to_sec() + t.arrival_latency - got)
                delivery.append(got - t.header.stamp.to_sec())
    a = np.array([t.arrival_latency for t in frames if t.first_frame]) * 1e6
    b = np.array([t.frame_age for t in frames if t.first_frame]) * 1e6
    age = np.array([t.frame_age for t in frames]) * 1e6
    pct = lambda x: {"p50": float(np.percentile(x, 50)), "p99": float(np.percentile(x, 99)),  # noqa: E731
                     "max": float(np.max(x)), "n": int(len(x))} if len(x) else None
    return {"path_a_us": pct(a), "path_b_us": pct(b), "command_age_us": pct(age), "cpu_percent": cpu,
            "processing_us": pct(np.array(processing) * 1e6), "base_hop_us": pct(np.array(base_hop) * 1e6),
            "delivery_us": pct(np.array(delivery) * 1e6),
            "probe_commands": sum(1 for t in probed if t.first_frame),
            "probe_path_a_us": pct(np.array([t.arrival_latency for t in probed if t.first_frame]) * 1e6),
            "processes": len(pids), "rss_kb": rss, "rss_growth_kb": rss[-1][1] - rss[1][1] if len(rss) > 1 else 0,
            "frames": len(frames), "frame_rate_hz": len(frames) / wall,
            "realtime_processes": sum(1 for p in pids if sched_policy(p) == 1),  # SCHED_FIFO
            "threads": threads, "steal_s": steal}


def arm_stack(timeout=30.0):
    """Arms the stack as a lab does (fuzzy_walker.arm: ft/tare and safety/arm) while the simulated sensor reads
    zero, nobody on the handle, then puts the bench's wrench on it. Raises if it will not arm within `timeout`
    [s], so that a bench of a stack that never moves fails instead of printing idle figures."""
    import rospy
    from geometry_msgs.msg import WrenchStamped
    from fuzzy_walker.arm import arm

    wrench = rospy.Publisher("sim/ft_wrench", WrenchStamped, queue_size=5, latch=True)

    def set_wrench(w):
        m = WrenchStamped()
        m.wrench.force.x, m.wrench.force.y, m.wrench.force.z = w[:3]
        m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z = w[3:]
        wrench.publish(m)

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and wrench.get_num_connections() == 0:
        time.sleep(0.1)
    set_wrench([0.0] * 6)
    time.sleep(0.5)  # the tare averages the latest samples (50 at 1 kHz): let the zero reach them
    ok, why = arm(tare=True, wait=max(0.0, deadline - time.monotonic()), say=lambda m: None)
    if not ok:
        raise RuntimeError("stack_bench: the stack would not arm: %s" % why)
    set_wrench(BENCH_WRENCH)  # the hand takes the handle once the walker is armed


class Floor:
    """The floor beside a configuration: bench/ft_relay (FW_BENCH_RELAY) on simulators of its own (LAUNCH's
    namespace floor/, the same settings as the stack's), running over the same windows as the stack, so that both
    see the same host at the same moments. Its figures come from its own records, taken at the same points of
    the path on the same clocks as the stack's (bench/ft_relay.cpp, doc/performance.md)."""

    def __init__(self, rdt, http, wire, log):
        self.rdt, self.http, self.wire, self.log = rdt, http, wire, log
        self.out = tempfile.NamedTemporaryFile(suffix=".txt", delete=False).name
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen([os.environ["FW_BENCH_RELAY"], "--port", str(self.rdt), "--calibration-url",
                                      "http://127.0.0.1:%d/netftcalapi.xml" % self.http, "--wire", self.wire,
                                      "--out", self.out], stdout=self.log, stderr=self.log)

    def alive(self):
        if self.proc.poll() is not None:
            raise RuntimeError("ft_relay exited with %d" % self.proc.returncode)

    def begin_main(self):
        self.alive()
        self.c0, self.th0, self.rss = cpu_ticks(self.proc.pid), thread_counters([self.proc.pid]), rss_kb(self.proc.pid)
        self.w0 = time.monotonic()

    def end_main(self):
        self.w1 = time.monotonic()
        wall = self.w1 - self.w0
        self.cpu = (cpu_ticks(self.proc.pid) - self.c0) / os.sysconf("SC_CLK_TCK") / wall * 100.0
        self.threads = thread_rates(self.th0, thread_counters([self.proc.pid]), wall)
        self.rss = [(0.0, self.rss), (wall, rss_kb(self.proc.pid))]

    def begin_probe(self):
        self.p0 = time.monotonic()

    def end_probe(self):
        self.p1 = time.monotonic()

    def finish(self):
        """Ends the relay and returns its figures in the stack's keys."""
        self.alive()
        self.proc.send_signal(signal.SIGTERM)
        if self.proc.wait(30) != 0:
            raise RuntimeError("ft_relay exited with %d" % self.proc.returncode)
        rec = np.loadtxt(self.out, ndmin=2)
        stamp, read, ready, written, mono = rec.T if len(rec) else [np.zeros(0)] * 5
        main_w = (mono >= self.w0) & (mono <= self.w1)
        probe_w = (mono >= self.p0) & (mono <= self.p1)
        pct = lambda x: {"p50": float(np.percentile(x, 50)), "p99": float(np.percentile(x, 99)),  # noqa: E731
                         "max": float(np.max(x)), "n": int(len(x))} if len(x) else None
        us = lambda x, w: (np.asarray(x) * 1e6)[w]  # noqa: E731
        frames = int(main_w.sum())
        return {"path_a_us": pct(us(ready - stamp, main_w)), "path_b_us": pct(us(written - stamp, main_w)),
                "command_age_us": pct(us(written - stamp, main_w)), "cpu_percent": self.cpu,
                "processing_us": pct(us(ready - read, probe_w)), "base_hop_us": pct(us(written - ready, probe_w)),
                "delivery_us": pct(us(read - stamp, probe_w)), "probe_commands": int(probe_w.sum()),
                "probe_path_a_us": pct(us(ready - stamp, probe_w)), "processes": 1, "rss_kb": self.rss,
                "rss_growth_kb": self.rss[-1][1] - self.rss[0][1], "frames": frames,
                "frame_rate_hz": frames / (self.w1 - self.w0), "realtime_processes": 0, "threads": self.threads}

    def kill(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if os.path.exists(self.out):
            os.unlink(self.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--log", default=os.devnull, help="roslaunch output")
    args = ap.parse_args()
    res = {}
    with open(args.log, "a") as log:
        for name in ORDER:
            print("stack_bench: %s, %.0f s ..." % (name, args.seconds), flush=True)
            res[name] = run_child(name, args.seconds, log)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)
    print(json.dumps(res))


def run_child(name, seconds, log):
    """Each configuration in a fresh interpreter: rospy cannot initialise a second node in one process."""
    p = subprocess.run([sys.executable, os.path.realpath(__file__), "--child", name, "--seconds", str(seconds)],
                       stdout=subprocess.PIPE, stderr=log, text=True)
    if p.returncode != 0:
        raise RuntimeError("stack_bench: the %s run failed (exit %d)" % (name, p.returncode))
    return json.loads(p.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        name = sys.argv[2]
        secs = float(sys.argv[4])
        print(json.dumps(run_config(*CONFIGS[name], seconds=secs, log=sys.stderr)))
    else:
        main()
