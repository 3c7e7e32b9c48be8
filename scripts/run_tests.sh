#!/usr/bin/env bash
# Builds fuzzy_walker and runs every test of the package through catkin: gtest (core), rostest (nodelet graph,
# walker.launch in the loop), roslaunch checks and test/python (oracles, analysis, simulator, CAN VM). Ends
# with one line "N passed, N failed" and exits non-zero on any failure: a failing step, a test that fails or
# skips, or a result file that is missing.
set -uo pipefail
source "$(dirname "$0")/common.sh"

fail() { echo "run_tests: $*"; echo "0 passed, 1 failed"; exit 1; }
[ -x "$venv/bin/python" ] || fail "no venv at $venv: run scripts/setup.sh first"
# the ROS underlay first: on Ubuntu, xacro (and rospy) live under /opt/ros/noetic, not in the venv
source_ros
"$venv/bin/python" -c 'import pytest, skfuzzy, xacro' 2>/dev/null || fail "the venv at $venv is incomplete: run scripts/setup.sh"
[ -x "$venv/bin/vermin" ] || fail "no vermin in $venv: run scripts/setup.sh"
[ -f "$state/can_vm/vmlinuz" ] || fail "no kernel for the CAN test VM in $state/can_vm: run scripts/setup.sh"

# Eigen 3.3.7 (Ubuntu 20.04's) for the compile check: FW_EIGEN337_DIR, else the test fixture shared/compat/
# beside any folder above the clone, else the system's own Eigen when it is 3.3.7 (on focal)
eigen337="${FW_EIGEN337_DIR:-}"
d="$here"
while [ -z "$eigen337" ] && [ "$d" != / ]; do
  d="$(dirname "$d")"
  [ -f "$d/shared/compat/eigen-3.3.7/Eigen/Core" ] && eigen337="$d/shared/compat/eigen-3.3.7"
done
macros=/usr/include/eigen3/Eigen/src/Core/util/Macros.h
if [ -z "$eigen337" ] && [ -f "$macros" ] && grep -q 'EIGEN_MAJOR_VERSION 3$' "$macros" && grep -q 'EIGEN_MINOR_VERSION 7$' "$macros"; then
  eigen337=/usr/include/eigen3
fi
[ -n "$eigen337" ] || fail "no Eigen 3.3.7 headers for the Noetic compile check: set FW_EIGEN337_DIR=<dir with Eigen/Core>"

export FW_ZED_FIXTURE=1
"$here/scripts/build.sh" all tests -DFW_WERROR=ON -DFW_PYTEST_PYTHON="$venv/bin/python" -DFW_COMPAT_EIGEN_DIR="$eigen337" \
  -DFW_VERMIN="$venv/bin/vermin" || fail "build failed"
expected="$pkg_build/expected_test_results.txt"
[ -f "$expected" ] || fail "the build wrote no list of expected test results ($expected)"
for want in rostest-test_integration_zed_zed_input.xml compat-eigen337.xml compat-python38.xml; do
  grep -qx "$want" "$expected" || fail "the build registered no $want (a test the test command must run)"
done
rm -rf "$results/fuzzy_walker"
mkdir -p "$results/fuzzy_walker"

set +u
source "$ws/devel/setup.bash"
set -u
export ROS_HOME="$state/ros_home" ROS_LOG_DIR="$state/ros_home/log"
mkdir -p "$ROS_LOG_DIR"
# every test must run here: a skip is a failure (test/python/conftest.py)
export FW_STRICT=1 FW_CAN_VM_DIR="$state/can_vm"

log="$state/run_tests.log"
echo "== catkin tests of fuzzy_walker (gtest, rostest, roslaunch-check, test/python) in $ws"
# one test at a time (-j1), since several rostests check timing (rates, 100 ms reactions) on two cores.
# Neither tool's run_tests fails when tests fail; the verdict comes from the result files below.
if [ "$tool" = catkin_tools ]; then
  (cd "$ws" && catkin build fuzzy_walker --no-deps --no-status --no-notify --make-args run_tests -j1 > "$log" 2>&1)
else
  (cd "$ws" && catkin_make run_tests_fuzzy_walker -j1 > "$log" 2>&1)
fi
step=$?
grep -aE '^\[ *(OK|FAILED) |^\[Testcase|\* RESULT|passed|failed' "$log" | tail -n 120
echo "(full output: $log)"

echo "== verdict"
extra=()
[ "$step" -eq 0 ] || extra=(--failed-step "the catkin test run exited $step (see $log)")
/usr/bin/python3 "$here/scripts/summarise_results.py" "$results/fuzzy_walker" --expected "$expected" "${extra[@]}"
