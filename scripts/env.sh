# Sets up this shell for the stack, after ./scripts/setup.sh and a build (./scripts/build.sh, or either README
# command):
#
#   source scripts/env.sh
#
# Sources the ROS underlay (Noetic's /opt/ros/noetic, when no ROS is sourced yet) and the workspace the scripts
# build (the enclosing catkin workspace, or <clone>_ws beside a bare clone), and puts the project's venv first on
# PATH (scikit-fuzzy and vermin for the tests, MediaPipe for pose_detector, and xacro on Debian), so roslaunch,
# rosrun and the tools work as in the quick starts. Sourced, not run; it changes nothing but this shell.
_fw_here="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
_fw_paths="$(bash -c 'source "$1/scripts/common.sh" && printf "%s\n%s\n" "$ws" "$venv"' _ "$_fw_here")" || {
  echo "env.sh: could not find the workspace (see scripts/common.sh)" >&2
  return 1 2>/dev/null || exit 1
}
_fw_ws="$(printf '%s\n' "$_fw_paths" | sed -n 1p)"
_fw_venv="$(printf '%s\n' "$_fw_paths" | sed -n 2p)"
if [ -z "${ROS_DISTRO:-}" ] && [ -f /opt/ros/noetic/setup.bash ]; then source /opt/ros/noetic/setup.bash; fi
if [ -f "$_fw_ws/devel/setup.bash" ]; then
  source "$_fw_ws/devel/setup.bash"
else
  echo "env.sh: $_fw_ws is not built yet: run ./scripts/build.sh first" >&2
fi
if [ -x "$_fw_venv/bin/python" ]; then
  export PATH="$_fw_venv/bin:/usr/bin:$PATH"
else
  echo "env.sh: no venv at $_fw_venv: run ./scripts/setup.sh first" >&2
fi
echo "fuzzy_walker: workspace $_fw_ws, venv $_fw_venv"
unset _fw_here _fw_paths _fw_ws _fw_venv
