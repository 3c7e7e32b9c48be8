#!/usr/bin/env bash
# Builds fuzzy_walker in a catkin workspace beside the clone (<clone>_ws, or $FW_WS), the repository linked in
# as its only package.
set -euo pipefail
source "$(dirname "$0")/common.sh"
mkdir -p "$ws/src"
[ -e "$ws/src/fuzzy_walker" ] || ln -s "$here" "$ws/src/fuzzy_walker"
set +u
source /opt/ros/noetic/setup.bash 2>/dev/null || true
set -u
cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 "$@" 2>&1 | tail -n 40
rc="${PIPESTATUS[0]}"
# catkin caches the test environment at configure time, and on a fresh workspace the generated Python
# messages do not exist yet, so the cache would leave them off PYTHONPATH for every rostest: configure again.
if [ "$rc" -eq 0 ] && ! grep -q "$ws/devel/lib/python3/dist-packages" build/catkin_generated/setup_cached.sh; then
  (cd build && cmake . >/dev/null)
fi
exit "$rc"
