#!/usr/bin/env bash
# Runs the nodelet graph on the bundled synthetic inputs for each intent under both steering laws and prints
# what it commands. Each run has its own ROS master on a free port and is stopped by PID.
set -uo pipefail
source "$(dirname "$0")/common.sh"
set +u
source "$ws/devel/setup.bash"
set -u
export ROS_HOME="$ws/ros_home" ROS_LOG_DIR="$ws/ros_home/log"
mkdir -p "$ROS_LOG_DIR"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://localhost:$port"
printf '%-10s %-11s %10s %12s %9s %10s  %s\n' intent controller "v [m/s]" "w [deg/s]" "torque" "angle" "note"
for controller in fuzzy admittance; do
  for scenario in left straight right; do
    roslaunch --port "$port" fuzzy_walker walker.launch scenario:="$scenario" controller:="$controller" \
      user:="${FW_USER:-5}" >"$ROS_LOG_DIR/graph_demo_${scenario}_${controller}.log" 2>&1 &
    pid=$!
    line=""
    for _ in $(seq 1 40); do  # up to 20 s for the graph to come up and settle
      sleep 0.5
      line=$(timeout 3 rostopic echo -n 1 controller/state 2>/dev/null | tr '\n' ' ')
      v=$(sed -n 's/.*linear_x: \([-0-9.e]*\).*/\1/p' <<<"$line")
      if [ -n "$v" ] && awk "BEGIN{exit !($v > 0.45)}"; then sleep 4; break; fi
    done
    line=$(timeout 3 rostopic echo -n 1 controller/state 2>/dev/null | tr '\n' ' ')
    kill -INT "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
    get() { sed -n "s/.* $1: \([^ ]*\).*/\1/p" <<<"$line"; }
    printf '%-10s %-11s %10.3f %12.1f %9.2f %10.2f  %s\n' "$scenario" "$controller" "$(get linear_x)" \
      "$(get angular_z_dps)" "$(get yaw_torque)" "$(get angle_deg)" "$(get note)"
  done
done
