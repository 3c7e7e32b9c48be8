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
- old: the F/T path before issue 18, FtInput on ft/raw with ft/handle for every sample;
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
CPU is the graph processes' user+system time over the main window, in % of one core; RSS is sampled every 5 s.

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
  <include file="$(find fuzzy_walker)/launch/walker.launch">
    <arg name="camera" value="external"/><arg name="base_interface" value="unix"/><arg name="unix_wire" value="{wire}"/><arg name="controller" value="fuzzy"/>
    <arg name="ft_address" value="127.0.0.1"/><arg name="ft_port" value="{rdt}"/>
    <arg name="ft_calibration_url" value="http://127.0.0.1:{http}/netftcalapi.xml"/>
    <arg name="standalone" value="{standalone}"/>
    <arg name="ft_handle_in_driver" value="{in_driver}"/><arg name="ft_handle_rate" value="{handle_rate}"/>
    <arg name="ft_coalesce" value="{coalesce}"/>
    <arg name="realtime_priority" value="{realtime_priority}"/>
    <arg name="control_thread" value="{control_thread}"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="sim_base" args="standalone fuzzy_walker/SimRangerBase" launch-prefix="nice -n 10">
    <param name="interface" value="unix"/><param name="unix_wire" value="{wire}"/>
  </node>
  <param name="ranger_base/publish_timing" value="true"/>
  <param name="ranger_base/phase_lock" value="{phase_lock}"/>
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
PROBE_SECONDS = 30.0  # 1,500 commands: a p99 from the 15th-worst, not the 8th (it moved by half between runs at 15 s)


def run_config(standalone, in_driver, handle_rate, phase_lock, realtime_priority=0, coalesce=True,
               control_thread="fw_control", seconds=60.0, log=None):
    from fuzzy_walker.graph import free_port
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    os.environ["ROS_MASTER_URI"] = env["ROS_MASTER_URI"]
    with tempfile.NamedTemporaryFile("w", suffix=".launch", delete=False) as f:
        f.write(LAUNCH.format(rdt=free_port(socket.SOCK_DGRAM), http=free_port(),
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
        return measure(proc, seconds)
    finally:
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


def measure(proc, seconds):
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
    # warm up: the driver fetches calibration, the base enters CAN mode, the walker starts moving
    deadline = time.monotonic() + 40.0
    while time.monotonic() < deadline and not [t for t in timings if t.arrival_latency < 0.05]:
        time.sleep(0.2)
    time.sleep(3.0)
    pids = graph_pids(proc.pid)
    timings.clear()
    c0 = {p: cpu_ticks(p) for p in pids}
    w0 = time.monotonic()
    rss = [(0.0, sum(rss_kb(p) for p in pids))]
    while time.monotonic() - w0 < seconds:
        time.sleep(5.0)
        rss.append((time.monotonic() - w0, sum(rss_kb(p) for p in pids)))
    wall = time.monotonic() - w0
    cpu = sum(cpu_ticks(p) - c0[p] for p in pids) / os.sysconf("SC_CLK_TCK") / wall * 100.0
    frames = list(timings)
    # probe window: the datagram times of every sample, to take the stack's own processing apart
    receipts = {}
    probe = rospy.Subscriber("ft/receipts", SampleReceipts,
                             lambda m: receipts.update((s.to_nsec(), r.to_sec()) for s, r in zip(m.stamps, m.received)),
                             queue_size=50, tcp_nodelay=True)
    time.sleep(2.0)
    timings.clear()
    time.sleep(PROBE_SECONDS)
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
            "realtime_processes": sum(1 for p in pids if sched_policy(p) == 1)}  # SCHED_FIFO


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--log", default=os.devnull, help="roslaunch output")
    args = ap.parse_args()
    res = {}
    with open(args.log, "a") as log:
        for name in CONFIGS:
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
