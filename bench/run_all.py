#!/usr/bin/env python3
"""Every performance figure in one run, printed as one table with its target and verdict (scripts/bench.sh).

- bench/stack_bench.py: the old and the new F/T path side by side on the same input (processing latency, the
  end-to-end paths, command age, CPU, RSS), the new one with a control thread per nodelet instead of the shared
  fw_control, and in standalone processes;
- bench_fuzzy_engine (Google Benchmark): fuzzy_walker's engine beside fuzzylite, the median of 5 runs;
- bench/ft_rate.py: the F/T driver's highest tested rate with zero loss;
- the core test's 2 Hz twist: what the controller sees, every sample against the 100 Hz mean;
- bench/pose_bench.py: pose_detector's milliseconds per frame, and its webcam mode's abduction beside the rgbd one.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.realpath(__file__))


def run(cmd, **kw):
    print("bench: " + " ".join(cmd), flush=True)
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


# The walker's defaults (walker.launch): the handle stage in FtDriver's thread, ft/handle at ft_handle_rate, the
# send tick locked to the commands' phase (every column but the free-running one).
DEFAULT = "driver_100"
FLOOR = "floor"
COLUMNS = [(FLOOR, "floor: ft_relay, no ROS, beside the default"), ("old", "old path: HandleStage, every sample"), ("driver", "driver stage, every sample"),
           ("driver_100", "driver stage, 100 Hz"),
           ("driver_100_nocoalesce", "driver stage, 100 Hz, a read per datagram"), ("driver_100_free", "driver stage, 100 Hz, free-running tick"),
           ("driver_100_own_threads", "driver stage, 100 Hz, a control thread per nodelet"),
           ("driver_100_standalone", "driver stage, 100 Hz, standalone"),
           ("driver_100_rt", "driver stage, 100 Hz, realtime_priority 20")]


def engine_runs(engine, n=5):
    """Median of n runs of the engine benchmark: (ours us, fuzzylite 100 us, ratio 100, fuzzylite matched us,
    ratio matched, every run's ratio at 100)."""
    runs = []
    for _ in range(n):
        txt = run([engine, "--benchmark_min_time=0.5"]).stdout
        ours = float(re.search(r"engine \(exact centroid\): ([0-9.]+) us", txt).group(1))
        fl100 = re.search(r"resolution 100: +([0-9.]+) us +-> ratio ([0-9.]+)x", txt)
        fl140 = re.search(r"resolution (\d+) \(coarsest.*?: ([0-9.]+) us +-> ratio ([0-9.]+)x", txt)
        runs.append((ours, float(fl100.group(1)), float(fl100.group(2)), fl140.group(1) if fl140 else "-",
                     float(fl140.group(2)) if fl140 else 0.0, float(fl140.group(3)) if fl140 else 0.0))
    runs.sort(key=lambda r: r[2])
    mid = runs[len(runs) // 2]
    return mid, [r[2] for r in runs]


def cpu_times():
    """/proc/stat's aggregate line: (steal, busy, total) [s] since boot, busy being every state but idle, iowait and
    steal."""
    f = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    tck = os.sysconf("SC_CLK_TCK")
    steal = f[7] if len(f) > 7 else 0
    return steal / tck, (sum(f[:8]) - f[3] - f[4] - steal) / tck, sum(f[:8]) / tck


def git_describe():
    r = subprocess.run(["git", "-C", HERE, "describe", "--always", "--dirty"], capture_output=True, text=True)
    return r.stdout.strip() or "unknown"


class Tee:
    """Prints and keeps every line, for the results file."""

    def __init__(self):
        self.lines = []

    def __call__(self, *args):
        line = " ".join(str(a) for a in args)
        print(line, flush=True)
        self.lines.append(line)


def main():
    started = time.time()
    st0, busy0, tot0 = cpu_times()
    commit = git_describe()
    seconds = float(os.environ.get("FW_BENCH_SECONDS", "60"))
    engine = os.environ["FW_BENCH_ENGINE"]

    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out_json = f.name
    log = os.environ.get("FW_BENCH_LOG", os.devnull)
    r = run([sys.executable, os.path.join(HERE, "stack_bench.py"), "--seconds", str(seconds), "--json", out_json,
             "--log", log])
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        return 1
    s = json.load(open(out_json))
    os.unlink(out_json)
    new, sep = s[DEFAULT], s["driver_100_standalone"]
    s[FLOOR] = new["floor"]  # the column: the floor beside the default, over the default's windows
    # realtime_exec falls back to normal priority, with a warning, where SCHED_FIFO is not permitted: say so in
    # the table rather than print a normal-priority run under the realtime name
    rt_ran = bool(s["driver_100_rt"]["realtime_processes"])
    if not rt_ran:
        print("bench: SCHED_FIFO was not permitted here (README, Real-time scheduling): the realtime_priority "
              "column ran at normal priority")
        COLUMNS[-1] = ("driver_100_rt", "realtime_priority 20 NOT PERMITTED HERE: normal priority")

    (ours, fl100, ratio100, matched, flm, ratiom), ratios = engine_runs(engine)

    rates = ["1000", "4000", "7000", "7812", "9000"]
    r = run([sys.executable, os.path.join(HERE, "ft_rate.py")] + rates)
    lossless, ft_lines = 0.0, []
    for line in r.stdout.splitlines():
        m = re.match(r"\s*([0-9.]+)\s+([0-9.]+)\s+(\d+)\s+(\d+)", line)
        if m:
            ft_lines.append("%s Hz sent, %s received, %s lost" % (m.group(1), m.group(2), m.group(3)))
            if int(m.group(3)) == 0 and int(m.group(4)) == 0:
                lossless = max(lossless, float(m.group(1)))
    # pose_detector's MediaPipe cost and geometry, in the venv that has mediapipe
    r = run([os.environ.get("FW_BENCH_PYTHON", sys.executable), os.path.join(HERE, "pose_bench.py")])
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        return 1
    pose = json.loads(r.stdout)
    r = run([os.environ["FW_BENCH_CORE_TEST"], "--gtest_filter=HandleAverager.TracksATwoHertzTwist*"])
    twist = re.search(r"every sample ([0-9.]+), 100 Hz mean ([0-9.]+), 50 Hz mean ([0-9.]+)", r.stdout)

    ok = lambda c: "met" if c else "**missed**"  # noqa: E731
    out = Tee()
    st1, busy1, tot1 = cpu_times()
    wall = time.time() - started
    steal = st1 - st0
    # everything the host ran over the run, this benchmark included, in % of its cores
    host_busy = 100.0 * (busy1 - busy0) / max(tot1 - tot0, 1e-9)

    def cells(key, fmt, with_max=False):
        vals = []
        for name, _ in COLUMNS:
            x = s[name].get(key)
            vals.append("-" if not x else (fmt % ((x["p50"], x["p99"], x["max"]) if with_max else (x["p50"], x["p99"]))))
        return vals

    floor = s[FLOOR]
    proc, proc_sep, proc_floor = new["processing_us"], sep["processing_us"], floor["processing_us"]
    r99, r50 = proc["p99"] / proc_floor["p99"], proc["p50"] / proc_floor["p50"]
    rcpu = new["cpu_percent"] / floor["cpu_percent"]
    rsep = proc_sep["p99"] / proc["p99"]
    out("# fuzzy_walker bench, %s, %s" % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(started)), commit))
    out()
    out("- date: %s; commit: `%s` (git describe --always --dirty); host: %d cores, %s"
        % (time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(started)), commit, os.cpu_count() or 0,
           os.uname().release))
    out("- run: %.0f s; %.0f s per configuration's main window, %.0f s probe window" % (wall, seconds, 30.0))
    out("- host: steal time %.1f s over the run (/proc/stat, all cores), %.1f s in the default's main window; every "
        "core busy %.1f %% of the run (this benchmark and everything else on the host)"
        % (steal, new.get("steal_s", 0.0), host_busy))
    out()
    out("Default (walker.launch): %s. The floor: bench/ft_relay, the same F/T-to-CAN work without ROS, on "
        "simulators of its own with the same settings, running beside each configuration over the same windows "
        "(doc/performance.md); its column is the one beside the default. Verdicts are on the default; the ratios "
        "against the floor and against standalone processes are from this run." % dict(COLUMNS)[DEFAULT])
    out()
    out("## Targets")
    out()
    out("| target | default | against | ratio | limit | verdict |")
    out("|---|---|---|---|---|---|")
    out("| processing p99 against the floor | %.0f µs | floor %.0f µs | %.2f× | ≤ 2× | %s |"
        % (proc["p99"], proc_floor["p99"], r99, ok(r99 <= 2.0)))
    out("| processing p50 against the floor | %.0f µs | floor %.0f µs | %.2f× | ≤ 1.5× | %s |"
        % (proc["p50"], proc_floor["p50"], r50, ok(r50 <= 1.5)))
    out("| CPU against the floor | %.1f %% | floor %.1f %% | %.2f× | ≤ 2× | %s |"
        % (new["cpu_percent"], floor["cpu_percent"], rcpu, ok(rcpu <= 2.0)))
    out("| CPU at walker.launch's defaults | %.1f %% | one core | | ≤ 5 %% | %s |"
        % (new["cpu_percent"], ok(new["cpu_percent"] <= 5.0)))
    out("| processing p99, standalone against one manager | %.0f µs | standalone %.0f µs | %.2f× | ≥ 2× | %s |"
        % (proc["p99"], proc_sep["p99"], rsep, ok(rsep >= 2.0)))
    age = new["command_age_us"]
    out("| command age at each 0x111 p99 | %.0f µs | | | ≤ 21,000 µs | %s |" % (age["p99"], ok(age["p99"] <= 21000)))
    out("| RSS growth over the window, every column | %+.2f MB | | | < 1 MB | %s |"
        % (new["rss_growth_kb"] / 1024, ok(all(s[n]["rss_growth_kb"] < 1024 for n, _ in COLUMNS))))
    out("| fuzzy inference against fuzzylite res. 100, median of 5 | %.3f µs | %.3f µs | %.1f× | ≥ 50× | %s |"
        % (ours, fl100, ratio100, ok(ratio100 >= 50)))
    out("| F/T driver, highest tested rate with zero loss | %.0f Hz | | | ≥ 7,000 Hz | %s |"
        % (lossless, ok(lossless >= 7000)))
    if twist:
        out("| 2 Hz twist, rms error of what the 50 Hz step sees (core::HandleAverager) | %s N m (100 Hz mean) | "
            "%s N m (every sample) | | lower | %s |" % (twist.group(2), twist.group(1),
                                                       ok(float(twist.group(2)) < float(twist.group(1)))))
    for t in pose["timing"]:
        if t["mode"].startswith("video"):
            out("| pose_detector %s, %s, p90 | %.1f ms | | | ≤ 33 ms | %s |"
                % (t["size"], t["mode"], t["p90"], ok(t["p90"] <= 33.3)))
    out()
    out("## Every column")
    out()
    out("| figure | " + " | ".join(c for _, c in COLUMNS) + " |")
    out("|---|" + "---|" * len(COLUMNS))
    row = lambda name, vals: out("| %s | %s |" % (name, " | ".join(vals)))  # noqa: E731
    row("processing: datagram read -> command at the CAN output [µs] p50 / p99 (probe window, n %d)" % proc["n"],
        cells("processing_us", "%.0f / %.0f"))
    row("delivery: RDT packet (stamp) -> datagram read [µs] p50 / p99", cells("delivery_us", "%.0f / %.0f"))
    row("CAN output: command there -> its first 0x111 written [µs] p50 / p99", cells("base_hop_us", "%.0f / %.0f"))
    row("path A: RDT packet -> command at the CAN output [µs] p50 / p99 / max", cells("path_a_us", "%.0f / %.0f / %.0f", True))
    row("path B: RDT packet -> 0x111 frame written [µs] p50 / p99 / max", cells("path_b_us", "%.0f / %.0f / %.0f", True))
    row("command age at each 0x111 frame [µs] p50 / p99 / max", cells("command_age_us", "%.0f / %.0f / %.0f", True))
    row("CPU at 1 kHz F/T, 30 Hz skeleton (not the floor), 50 Hz CAN [%% of one core], %.0f s" % seconds,
        ["%.1f" % s[n]["cpu_percent"] for n, _ in COLUMNS])
    row("steal time in the main window [s]", ["%.1f" % s[n].get("steal_s", 0.0) for n, _ in COLUMNS])
    beside = lambda n, f: f(s[n]["floor"]) if n != FLOOR else "(this)"  # noqa: E731
    row("the floor beside this column, same windows: processing p50 / p99 [µs], CPU [%]",
        [beside(n, lambda f: "%.0f / %.0f, %.1f" % (f["processing_us"]["p50"], f["processing_us"]["p99"],
                                                    f["cpu_percent"])) for n, _ in COLUMNS])
    row("this column against the floor beside it: processing p50, p99, CPU",
        [beside(n, lambda f: "%.1f×, %.1f×, %.1f×" % (s[n]["processing_us"]["p50"] / f["processing_us"]["p50"],
                                                     s[n]["processing_us"]["p99"] / f["processing_us"]["p99"],
                                                     s[n]["cpu_percent"] / f["cpu_percent"])) for n, _ in COLUMNS])
    row("RSS: start -> end [MB], growth",
        ["%.1f -> %.1f, %+.2f" % (s[n]["rss_kb"][0][1] / 1024, s[n]["rss_kb"][-1][1] / 1024, s[n]["rss_growth_kb"] / 1024)
         for n, _ in COLUMNS])
    row("wake-ups of the measured processes [1/s] (voluntary context switches)",
        ["%.0f" % sum(t["wakeups_per_s"] for t in s[n].get("threads", [])) for n, _ in COLUMNS])
    row("frames (rate, processes)", ["%d (%.1f Hz, %d)" % (s[n]["frames"], s[n]["frame_rate_hz"], s[n]["processes"])
                                     for n, _ in COLUMNS])
    out()
    out("Realtime column: %s." % ("SCHED_FIFO 20 for the manager, 21 for the F/T receive thread" if rt_ran else
                                   "SCHED_FIFO NOT PERMITTED HERE, it ran at normal priority"))
    out("Fuzzy engine runs (ratio at res. 100): %s; fuzzylite at res. %s (the coarsest within 0.05 deg/s): %.3f µs, %.1f×."
        % (", ".join("%.1f×" % x for x in ratios), matched, flm, ratiom))
    out("F/T: " + "; ".join(ft_lines))
    for t in pose["timing"]:
        out("pose_detector, MediaPipe %s model_complexity %d, %s, %s [ms/frame]: median %.1f, p90 %.1f (n %d)"
            % (pose["mediapipe"], t["complexity"], t["size"], t["mode"], t["median"], t["p90"], t["n"]))
    for m in pose["modes"]:
        out("pose_detector modes, %s, %s arm: shoulder abduction rgbd %.1f, webcam %.1f deg, difference %+.1f "
            "(visibility of shoulder, elbow, hip %s)" % (m["photograph"], m["arm"], m["rgbd_deg"], m["world_deg"],
                                                         m["difference_deg"], ", ".join("%.2f" % v for v in m["visibility"])))
    out()
    out("## Threads: wake-ups per second over the main window (/proc/PID/task/*/status and stat)")
    out()
    for name in (FLOOR, DEFAULT):
        out("%s (%s):" % (dict(COLUMNS)[name], name))
        out()
        out("| thread | tid | wake-ups/s (voluntary switches) | every switch/s | CPU [% of one core] |")
        out("|---|---|---|---|---|")
        for t in s[name].get("threads", []):
            if t["wakeups_per_s"] >= 0.5 or t["cpu_percent"] >= 0.05:
                out("| %s | %d | %.1f | %.1f | %.2f |" % (t["name"], t["tid"], t["wakeups_per_s"], t["switches_per_s"],
                                                       t["cpu_percent"]))
        out()
    path = results_path(started, commit)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out.lines) + "\n")
    print("bench: results written to %s" % path)
    return 0


def results_path(started, commit):
    """FW_BENCH_RESULTS, or results/bench/<UTC date and time>-<git describe>.md in the checkout."""
    return os.environ.get("FW_BENCH_RESULTS") or os.path.join(
        os.path.dirname(HERE), "results", "bench", "%s-%s.md" % (time.strftime("%Y-%m-%d-%H%M", time.gmtime(started)), commit))


if __name__ == "__main__":
    sys.exit(main())
