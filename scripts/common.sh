# Sourced by the other scripts: where the catkin workspace lives and a sane environment for ROS 1 tools.
# The workspace sits beside the clone, not inside it: roslaunch and rospack walk a package's folder, and a
# workspace inside the package (which links back to it) would be walked forever.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ws="${FW_WS:-${here}_ws}"
venv="$ws/venv"
# ROS 1 Python tools need the system interpreter, not a pyenv/venv python3 that may come first on PATH
export PATH="/usr/bin:$PATH"

# Builds the package and puts its workspace in this shell (for scripts that run ROS tools afterwards).
use_built_workspace() {
  "$here/scripts/build.sh" all >/dev/null
  set +u
  source "$ws/devel/setup.bash"
  set -u
  export ROS_HOME="${ROS_HOME:-$ws/ros_home}"
}
