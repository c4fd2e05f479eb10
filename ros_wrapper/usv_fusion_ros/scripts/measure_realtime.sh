#!/usr/bin/env bash
# Real-time measurement of usv_fusion_node (README, "Real time and CPU"): starts a master on its
# own port, the node with the library's YAML configuration, and realtime_probe (1 kHz Imu, 10 Hz
# NavSatFix + TwistStamped, 20 Hz heading, wall-clock stamps); prints latency, drops and CPU.
#   rosrun usv_fusion_ros measure_realtime.sh [SECONDS]     (after sourcing install/setup.bash)
# The load of the machine is printed first: other processes compete for the same cores.
set -euo pipefail
export PATH=/usr/bin:$PATH
SECONDS_TO_MEASURE=${1:-60}
PORT=${USV_FUSION_PROBE_PORT:-11459}
export ROS_MASTER_URI=http://localhost:$PORT
export ROS_HOME=${ROS_HOME:-$(mktemp -d /tmp/usv_fusion_probe.XXXXXX)}
export ROS_LOG_DIR=$ROS_HOME/log
CONFIG=${USV_FUSION_CONFIG:-$(rospack find usv_fusion_ros)/config/usv_fusion.yaml}

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

roscore -p "$PORT" >"$ROS_HOME/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.1; done
rosparam load "$CONFIG" /usv_fusion_node
# rosrun execs the node, so $! is the node's own pid.
# USV_FUSION_NODE_ARGS: extra private parameters, e.g. "_publish_tf:=false".
# USV_FUSION_RT_PRIORITY=N: run the node and the probe with SCHED_FIFO priority N (chrt), as a
# real-time deployment would (launch file: launch_prefix:="chrt -f N").
RT=()
if [ -n "${USV_FUSION_RT_PRIORITY:-}" ]; then RT=(chrt -f "$USV_FUSION_RT_PRIORITY"); fi
"${RT[@]}" rosrun usv_fusion_ros usv_fusion_node __name:=usv_fusion_node ${USV_FUSION_NODE_ARGS:-} >"$ROS_HOME/node.log" 2>&1 &
node=$!
pids+=($node)
echo "usv_fusion_node pid $node; load average: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; scheduling: ${RT[*]:-normal}"
# USV_FUSION_BARE=tcp|udp: also run bare_subscriber (an empty inline imu/data callback) over the
# same window: what roscpp's reception costs by itself.
bare_pid=
if [ -n "${USV_FUSION_BARE:-}" ]; then
  bare=()
  [ "$USV_FUSION_BARE" = udp ] && bare=(--udp)
  rosrun usv_fusion_ros bare_subscriber --warmup 5 --duration "$SECONDS_TO_MEASURE" "${bare[@]}" &
  bare_pid=$!
  pids+=($bare_pid)
fi
"${RT[@]}" rosrun usv_fusion_ros realtime_probe --duration "$SECONDS_TO_MEASURE" --pid "$node"
if [ -n "$bare_pid" ]; then wait "$bare_pid" || true; fi
