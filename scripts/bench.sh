#!/usr/bin/env bash
# Performance of the whole stack (issue 9), one table: latency (one manager vs standalone processes), CPU
# and RSS over FW_BENCH_SECONDS (default 60) at nominal rates, fuzzy engine vs fuzzylite, F/T lossless rate,
# command age at the base. About 4 minutes. Needs scripts/setup.sh first.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$here/scripts/build.sh" all tests >/dev/null  # the core test binary prints the F/T averaging figure
use_built_workspace
export FW_BENCH_ENGINE="$ws/devel/lib/fuzzy_walker/bench_fuzzy_engine"
export FW_BENCH_CORE_TEST="$ws/devel/lib/fuzzy_walker/fuzzy_walker_core_test"
export FW_BENCH_LOG="$state/bench.log"
: > "$FW_BENCH_LOG"
/usr/bin/python3 "$here/bench/run_all.py"
