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

HERE = os.path.dirname(os.path.realpath(__file__))


def run(cmd, **kw):
    print("bench: " + " ".join(cmd), flush=True)
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


# The walker's defaults (walker.launch): the handle stage in FtDriver's thread, ft/handle at ft_handle_rate, the
# send tick locked to the commands' phase (every column but the free-running one).
DEFAULT = "driver_100"
COLUMNS = [("old", "old path: HandleStage, every sample"), ("driver", "driver stage, every sample"),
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


def main():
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

    def cells(key, fmt, with_max=False):
        out = []
        for name, _ in COLUMNS:
            x = s[name].get(key)
            out.append("-" if not x else (fmt % ((x["p50"], x["p99"], x["max"]) if with_max else (x["p50"], x["p99"]))))
        return out

    print()
    print("Default (walker.launch): %s. Verdicts are on the default; the ratio on the default in one manager "
          "against the same in standalone processes." % dict(COLUMNS)[DEFAULT])
    print()
    print("| figure | " + " | ".join(c for _, c in COLUMNS) + " | target | verdict |")
    print("|---|" + "---|" * (len(COLUMNS) + 2))
    proc, proc_sep = new["processing_us"], sep["processing_us"]
    row = lambda name, vals, target, verdict: print(  # noqa: E731
        "| %s | %s | %s | %s |" % (name, " | ".join(vals), target, verdict))
    row("2. processing: datagram read by FtDriver -> command at ranger_base [µs] p50 / p99 (probe window, n %d)"
        % proc["n"], cells("processing_us", "%.0f / %.0f"),
        "p99 ≤ 500 µs (realtime_priority 20: %s); ≥ 2× lower than standalone (%.1f× at p99)"
        % (ok(s["driver_100_rt"]["processing_us"]["p99"] <= 500) if rt_ran else "not permitted here",
           proc_sep["p99"] / proc["p99"]),
        "%s, %s" % (ok(proc["p99"] <= 500), ok(proc_sep["p99"] / proc["p99"] >= 2.0)))
    row("2. delivery: RDT packet (stamp) -> datagram read by FtDriver [µs] p50 / p99", cells("delivery_us", "%.0f / %.0f"),
        "(the simulated sensor, the loopback, the receive thread's wake-up)", "")
    row("2. ranger_base: command received -> its first 0x111 written [µs] p50 / p99", cells("base_hop_us", "%.0f / %.0f"),
        "(phase-locked: send_delay 2 ms after the latest recent arrival, at most 9 ms after the expected one)", "")
    row("1A. RDT packet -> command at ranger_base [µs] p50 / p99 / max (sensor stamp on)",
        cells("path_a_us", "%.0f / %.0f / %.0f", True), "(includes the simulator's and the loopback's jitter)", "")
    row("1B. RDT packet -> 0x111 frame written [µs] p50 / p99 / max", cells("path_b_us", "%.0f / %.0f / %.0f", True), "", "")
    age = new["command_age_us"]
    row("3. command age at each 0x111 frame [µs] p50 / p99 / max", cells("command_age_us", "%.0f / %.0f / %.0f", True),
        "p99 ≤ 21,000 µs (free-running tick: %s)" % ok(s["driver_100_free"]["command_age_us"]["p99"] <= 21000),
        ok(age["p99"] <= 21000))
    row("2. CPU of the stack at 1 kHz F/T, 30 Hz skeleton, 50 Hz CAN [%% of one core], %.0f s" % seconds,
        ["%.1f" % s[n]["cpu_percent"] for n, _ in COLUMNS], "≤ 10 %", ok(new["cpu_percent"] <= 10.0))
    row("2. RSS of the stack: start -> end [MB], growth",
        ["%.1f -> %.1f, %+.2f" % (s[n]["rss_kb"][0][1] / 1024, s[n]["rss_kb"][-1][1] / 1024, s[n]["rss_growth_kb"] / 1024)
         for n, _ in COLUMNS], "growth < 1 MB", ok(all(s[n]["rss_growth_kb"] < 1024 for n, _ in COLUMNS)))
    blank = [""] * (len(COLUMNS) - 1)
    row("4. fuzzy inference [µs], median of 5 runs: fuzzy_walker / fuzzylite res. 100 (res. %s)" % matched,
        ["%.3f / %.3f (%.3f): %.1f× (%.1f×); runs %s" % (ours, fl100, flm, ratio100, ratiom,
                                                       ", ".join("%.1f×" % x for x in ratios))] + blank,
        "≥ 50× vs fuzzylite res. 100", ok(ratio100 >= 50))
    row("F/T driver, highest tested rate with zero loss [Hz]", ["%.0f" % lossless] + blank, "≥ 7000 Hz", ok(lossless >= 7000))
    if twist:
        row("2 Hz wrist twist (1 N m) on an 83 Hz, 0.3 N m vibration and 0.1 N m noise: rms error of what the 50 Hz "
            "step sees [N m] (core::HandleAverager)",
            [twist.group(1) if name in ("old", "driver") else twist.group(2) for name, _ in COLUMNS],
            "the mean tracks better than every sample", ok(float(twist.group(2)) < float(twist.group(1))))
    for t in pose["timing"]:
        node = t["mode"].startswith("video")
        row("5. pose_detector, MediaPipe %s model_complexity %d, %s, %s [ms/frame] median / p90 (n %d)"
            % (pose["mediapipe"], t["complexity"], t["size"], t["mode"], t["n"]),
            ["%.1f / %.1f" % (t["median"], t["p90"])] + blank,
            "≤ 33 ms: keeps up with a 30 Hz camera" if node else "(after the person is lost)",
            ok(t["p90"] <= 33.3) if node else "")
    print()
    print("pose_detector, the two modes on the same photographs (shoulder abduction [deg]; rgbd: 2D keypoints on a "
          "flat synthetic depth, i.e. the image-plane angle; webcam: MediaPipe's world landmarks):")
    for m in pose["modes"]:
        print("  %s, %s arm: rgbd %.1f, webcam %.1f, difference %+.1f (visibility of shoulder, elbow, hip %s)"
              % (m["photograph"], m["arm"], m["rgbd_deg"], m["world_deg"], m["difference_deg"],
                 ", ".join("%.2f" % v for v in m["visibility"])))
    print()
    print("F/T: " + "; ".join(ft_lines))
    print("frames: " + ", ".join("%s %d (%.1f Hz, %d processes)" % (n, s[n]["frames"], s[n]["frame_rate_hz"],
                                                                   s[n]["processes"]) for n, _ in COLUMNS))
    return 0


if __name__ == "__main__":
    sys.exit(main())
