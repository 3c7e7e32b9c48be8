#!/usr/bin/env bash
# Runs each timing-sensitive rostest ROUNDS times in a row (default 20) beside HOGS busy-looping shells (default 2,
# this script's own children, killed when it ends), after a build (./scripts/build.sh all tests). Prints one line
# per run, "<round> PASS|FAIL <test>", keeps each failing run's output in $OUT (default /tmp/fw_stress), and ends
# with "N passed, N failed"; exits 1 on any failure. TESTS="a b" runs only those.
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
set +u
source "$here/scripts/env.sh" > /dev/null || exit 1
set -u
export ROS_HOME="${ROS_HOME:-$(mktemp -d)}"
out="${OUT:-/tmp/fw_stress}"
mkdir -p "$out"
tests="${TESTS:-clock_step safety_estop safety_no_hand safety_ft_stale safety_ft_unhealthy safety_vision
  safety_base_fault safety_base_remote safety_bad_command second_commander let_go under_load send_phase cmd_rate
  control_threads control_hang ranger_base_inproc ranger_base_unix intruder arming realtime}"
hogs=()
for _ in $(seq 1 "${HOGS:-2}"); do (while :; do :; done) & hogs+=($!); done
trap '[ ${#hogs[@]} -eq 0 ] || kill "${hogs[@]}" 2>/dev/null' EXIT
passed=0 failed=0
for round in $(seq 1 "${ROUNDS:-20}"); do
  for t in $tests; do
    log="$(timeout 400 rostest --text fuzzy_walker "$t.test" 2>&1)"
    # a rostest passes on "RESULT: SUCCESS"; a bare unittest (no rostest summary) on "OK" without a failure
    if grep -q "RESULT: SUCCESS" <<< "$log" || { grep -q "^OK$" <<< "$log" && ! grep -qE "FAILED|FAILURE" <<< "$log"; }; then
      echo "$round PASS $t"; passed=$((passed + 1))
    else
      echo "$round FAIL $t (output: $out/${t}_$round.log)"; printf '%s\n' "$log" > "$out/${t}_$round.log"
      failed=$((failed + 1))
    fi
  done
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
