#!/usr/bin/env bash
# Builds fuzzy_walker in a catkin workspace beside the clone (<clone>_ws, or $FW_WS), the repository linked in
# as its only package.
set -euo pipefail
source "$(dirname "$0")/common.sh"
# FW_ZED_FIXTURE=1 (the test command): first build test/fixtures/zed_interfaces in an underlay, so the ZED
# adapter is compiled and tested; never on a walker, where the real zed_interfaces comes from the ZED wrapper.
zed_args=()
if [ "${FW_ZED_FIXTURE:-0}" = 1 ]; then
  zws="$ws/zed_fixture_ws"
  mkdir -p "$zws/src"
  [ -e "$zws/src/zed_interfaces" ] || ln -s "$here/test/fixtures/zed_interfaces" "$zws/src/zed_interfaces"
  (cd "$zws" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null 2>&1) ||
    { echo "build: the zed_interfaces fixture failed to build"; exit 1; }
  set +u
  source "$zws/devel/setup.bash"
  set -u
  zed_args=(-Dzed_interfaces_DIR="$zws/devel/share/zed_interfaces/cmake")
fi
mkdir -p "$ws/src"
[ -e "$ws/src/fuzzy_walker" ] || ln -s "$here" "$ws/src/fuzzy_walker"
set +u
source /opt/ros/noetic/setup.bash 2>/dev/null || true
set -u
cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  "${zed_args[@]}" "$@" 2>&1 | tail -n 40
rc="${PIPESTATUS[0]}"
# catkin caches the test environment at configure time, and on a fresh workspace the generated Python
# messages do not exist yet, so the cache would leave them off PYTHONPATH for every rostest: configure again.
if [ "$rc" -eq 0 ] && ! grep -q "$ws/devel/lib/python3/dist-packages" build/catkin_generated/setup_cached.sh; then
  (cd build && cmake . >/dev/null)
fi
exit "$rc"
