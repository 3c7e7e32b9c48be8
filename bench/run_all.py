#!/usr/bin/env python3
"""Every performance figure of issue 9 in one run, printed as one table with its target (scripts/bench.sh).

1-2, 5: bench/stack_bench.py (latency paths A and B, one manager vs standalone, CPU, RSS, command age);
3: bench_fuzzy_engine (Google Benchmark, fuzzy_walker's engine beside fuzzylite);
4: bench/ft_rate.py (F/T driver, the highest tested rate with zero loss).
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


def main():
    seconds = float(os.environ.get("FW_BENCH_SECONDS", "60"))
    engine = os.environ["FW_BENCH_ENGINE"]
    rows = []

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
    one, sep, dec = s["one_manager"], s["standalone"], s["one_manager_handle100"]

    def lat(name, key):
        a, b = one[key], sep[key]
        return (name, "%.0f / %.0f / %.0f" % (a["p50"], a["p99"], a["max"]),
                "%.0f / %.0f / %.0f" % (b["p50"], b["p99"], b["max"]), "%.1f× / %.1f×" % (b["p50"] / a["p50"], b["p99"] / a["p99"]))

    r = run([engine, "--benchmark_min_time=0.5"])
    txt = r.stdout
    ours = float(re.search(r"engine \(exact centroid\): ([0-9.]+) us", txt).group(1))
    fl100 = re.search(r"resolution 100: +([0-9.]+) us +-> ratio ([0-9.]+)x", txt)
    fl140 = re.search(r"resolution 140 .*?: ([0-9.]+) us +-> ratio ([0-9.]+)x", txt)

    rates = ["1000", "4000", "7000", "7812", "9000"]
    r = run([sys.executable, os.path.join(HERE, "ft_rate.py")] + rates)
    lossless, ft_lines = 0.0, []
    for line in r.stdout.splitlines():
        m = re.match(r"\s*([0-9.]+)\s+([0-9.]+)\s+(\d+)\s+(\d+)", line)
        if m:
            ft_lines.append("%s Hz sent, %s received, %s lost" % (m.group(1), m.group(2), m.group(3)))
            if int(m.group(3)) == 0 and int(m.group(4)) == 0:
                lossless = max(lossless, float(m.group(1)))

    ok = lambda c: "met" if c else "**missed**"  # noqa: E731
    a99, s99 = one["path_a_us"]["p99"], sep["path_a_us"]["p99"]
    print()
    print("| figure | one manager | standalone processes | ratio (standalone / one) | target | verdict |")
    print("|---|---|---|---|---|---|")
    n = lat("1A. RDT packet -> command at ranger_base [µs] p50 / p99 / max", "path_a_us")
    print("| %s | %s | %s | %s | p99 ≤ 500 µs, ≥ 2× lower than standalone | %s, %s |" % (
        n + (ok(a99 <= 500), ok(s99 / a99 >= 2.0))))
    n = lat("1B. RDT packet -> 0x111 frame written [µs] p50 / p99 / max", "path_b_us")
    print("| %s | %s | %s | %s | (includes the wait for the 50 Hz send tick) | |" % n)
    print("| 2. CPU of the stack at 1 kHz F/T, 30 Hz skeleton, 50 Hz CAN [%% of one core], %.0f s | %.1f | %.1f | | ≤ 10 %% | %s |" % (
        seconds, one["cpu_percent"], sep["cpu_percent"], ok(one["cpu_percent"] <= 10.0)))
    print("| 2. RSS of the stack: start -> end [MB], growth | %.1f -> %.1f, %+.2f | %.1f -> %.1f, %+.2f | | growth < 1 MB | %s |" % (
        one["rss_kb"][0][1] / 1024, one["rss_kb"][-1][1] / 1024, one["rss_growth_kb"] / 1024,
        sep["rss_kb"][0][1] / 1024, sep["rss_kb"][-1][1] / 1024, sep["rss_growth_kb"] / 1024,
        ok(one["rss_growth_kb"] < 1024)))
    print("| 3. fuzzy inference [µs]: fuzzy_walker / fuzzylite res. 100 / res. 140 | %.3f / %s / %s | | %s× / %s× | ≥ 50× vs fuzzylite (res. 100) | %s |" % (
        ours, fl100.group(1), fl140.group(1), fl100.group(2), fl140.group(2), ok(float(fl100.group(2)) >= 50)))
    print("| 4. F/T driver, highest tested rate with zero loss [Hz] | %.0f | | | ≥ 7000 Hz | %s |" % (lossless, ok(lossless >= 7000)))
    age = one["command_age_us"]
    print("| 5. command age at each 0x111 frame [µs] p50 / p99 / max | %.0f / %.0f / %.0f | %.0f / %.0f / %.0f | | ≤ 21,000 µs (1 ms beyond the 20 ms period) | %s |" % (
        age["p50"], age["p99"], age["max"], sep["command_age_us"]["p50"], sep["command_age_us"]["p99"],
        sep["command_age_us"]["max"], ok(age["p99"] <= 21000)))
    print()
    # the old and the new F/T path on the same input, in this run: ft/handle for every sample vs at 100 Hz
    r = run([os.environ["FW_BENCH_CORE_TEST"], "--gtest_filter=HandleAverager.TracksATwoHertzTwist*"])
    twist = re.search(r"every sample ([0-9.]+), 100 Hz mean ([0-9.]+), 50 Hz mean ([0-9.]+)", r.stdout)
    print("| F/T path, one manager | ft/handle every sample (1 kHz) | ft/handle at 100 Hz, mean of the samples between |")
    print("|---|---|---|")
    print("| CPU of the stack [%% of one core] | %.1f | %.1f |" % (one["cpu_percent"], dec["cpu_percent"]))
    for name, key in (("RDT packet -> command at ranger_base [µs] p50 / p99", "path_a_us"),
                      ("command age at each 0x111 frame [µs] p50 / p99", "command_age_us")):
        print("| %s | %.0f / %.0f | %.0f / %.0f |" % (name, one[key]["p50"], one[key]["p99"], dec[key]["p50"],
                                                     dec[key]["p99"]))
    if twist:
        print("| 2 Hz wrist twist (1 N m) on an 83 Hz, 0.3 N m vibration and 0.1 N m noise, rms error of what the "
              "50 Hz step sees [N m] (core::HandleAverager) | %s | %s |" % (twist.group(1), twist.group(2)))
    print()
    print("F/T: " + "; ".join(ft_lines))
    print("frames: %d in one manager (%.1f Hz), %d standalone; stack processes: %d and %d" % (
        one["frames"], one["frame_rate_hz"], sep["frames"], one["processes"], sep["processes"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
