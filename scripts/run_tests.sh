#!/usr/bin/env bash
# Builds fuzzy_walker and runs every test: gtest (core), rostest (nodelet graph), Python (oracles, analysis).
# Ends with one line "N passed, N failed"; exits non-zero on any failure.
set -uo pipefail
source "$(dirname "$0")/common.sh"
results="$ws/build/test_results"

export FW_ZED_FIXTURE=1
"$here/scripts/build.sh" all tests || { echo "build failed"; echo "0 passed, 1 failed"; exit 1; }
rm -rf "$results"
mkdir -p "$results/fuzzy_walker"

set +u
source "$ws/devel/setup.bash"
set -u
export ROS_HOME="$ws/ros_home" ROS_LOG_DIR="$ws/ros_home/log"
mkdir -p "$ROS_LOG_DIR"

echo "== catkin tests (gtest, rostest)"
# -j1: one test at a time, since several rostests check timing (rates, 100 ms reactions) on two cores
# the whole output goes to a log; the summary below names every failure with its message
(cd "$ws" && catkin_make run_tests -j1 -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 > "$ws/run_tests.log" 2>&1)
grep -aE '^\[ *(OK|FAILED) |^\[Testcase|\* RESULT' "$ws/run_tests.log" | tail -n 120
echo "(full output: $ws/run_tests.log)"

echo "== Python tests (fuzzylite and scikit-fuzzy oracles, CAN on a real kernel in a VM)"
export FW_FIS_TOOL="$ws/devel/lib/fuzzy_walker/fis_tool"
export FW_CAN_VM_DIR="$ws/can_vm" FW_VM_PROBE="$ws/devel/lib/fuzzy_walker/ranger_vm_probe"
(cd "$here" && "$venv/bin/python" -m pytest -q -p no:cacheprovider test/python \
  --junitxml="$results/fuzzy_walker/pytest-python.xml" 2>&1 | tail -n 30)

echo "== verdict (catkin_test_results)"
catkin_test_results --all "$results" | tail -n 3 || true
/usr/bin/python3 "$here/scripts/summarise_results.py" "$results"
