#!/usr/bin/env bash
# libFuzzer targets under ASan + UBSan. Usage: scripts/fuzz.sh ranger|rdt [runs]. Needs clang with its runtime
# (Debian 12: apt install clang libclang-rt-14-dev; Ubuntu 20.04: apt install clang), which setup.sh does not install:
# fuzzing is not part of the test command; run it by hand or in a nightly job.
set -euo pipefail
source "$(dirname "$0")/common.sh"
target="${1:-ranger}"
runs="${2:-1000000}"
out="$state/fuzz"
mkdir -p "$out/corpus_$target"
case "$target" in
  ranger)
    sources=(test/fuzz/fuzz_ranger_feedback.cpp src/core/base/ranger_protocol.cpp src/core/base/ackermann.cpp
             src/io/can_bus.cpp src/io/ranger_driver.cpp) ;;
  rdt)
    sources=(test/fuzz/fuzz_rdt_packet.cpp src/core/ft/rdt_protocol.cpp) ;;
  *) echo "unknown target $target (known: ranger, rdt)"; exit 2 ;;
esac
cd "$here"
clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Iinclude \
  -I/usr/include/eigen3 "${sources[@]}" -o "$out/fuzz_$target" -lpthread
"$out/fuzz_$target" -runs="$runs" -max_len=512 "$out/corpus_$target"
