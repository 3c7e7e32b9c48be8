#!/usr/bin/env bash
# Performance of the whole stack, one table with every target and its verdict: the floor (bench/ft_relay, the
# same F/T-to-CAN work without ROS) and the stack's configurations side by side on the same input (processing
# latency, end-to-end latency, command age, CPU, RSS, wake-ups per thread over FW_BENCH_SECONDS, default 60, at
# nominal rates), the stack's ratios to the floor, fuzzy engine vs fuzzylite (median of 5 runs), F/T lossless
# rate, pose_detector's ms per frame. Writes the table with the date, the commit and the host's steal time to
# results/bench/<date>-<commit>.md (FW_BENCH_RESULTS overrides) and prints that path. About 20 minutes.
# Needs scripts/setup.sh first.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$here/scripts/build.sh" all tests >/dev/null  # the core test binary prints the F/T averaging figure
use_built_workspace
export FW_BENCH_ENGINE="$ws/devel/lib/fuzzy_walker/bench_fuzzy_engine"
export FW_BENCH_RELAY="$ws/devel/lib/fuzzy_walker/ft_relay"
export FW_BENCH_CORE_TEST="$ws/devel/lib/fuzzy_walker/fuzzy_walker_core_test"
export FW_BENCH_LOG="$state/bench.log"
export FW_BENCH_PYTHON="$venv/bin/python"  # bench/pose_bench.py needs mediapipe
: > "$FW_BENCH_LOG"
/usr/bin/python3 "$here/bench/run_all.py"
