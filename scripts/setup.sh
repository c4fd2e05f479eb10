#!/usr/bin/env bash
# Installs every system dependency (Debian bookworm, as root or through sudo) and builds the
# workspace with colcon: the library, its programs, tests and benchmarks, and the ROS package.
#   setup.sh              install what is missing, then build everything
#   setup.sh --packages   install what is missing only (scripts/demo.sh builds the main job itself)
# Safe to run again and again: apt is skipped when everything is already installed.
set -euo pipefail
cd "$(dirname "$0")/.."
# Debian's python first: colcon's ROS/catkin support needs its catkin_pkg (a pyenv python lacks it).
export PATH=/usr/bin:$PATH

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libyaml-cpp-dev libboost-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libgeographiclib-dev libcli11-dev
  python3 python3-numpy python3-matplotlib
  colcon python3-colcon-cmake python3-colcon-bash python3-colcon-test-result python3-colcon-ros python3-colcon-output
  # ROS 1 (ros_wrapper/usv_fusion_ros): catkin, roscpp, the message packages, tf2, roscore/roslaunch,
  # rostest, rosrun, and the Python message modules that rostopic echo and rosbag need.
  ros-core-dev libtf2-ros-dev libtf2-msgs-dev python3-rostest rosbash
  python3-std-msgs python3-sensor-msgs python3-geometry-msgs python3-nav-msgs python3-diagnostic-msgs
  python3-tf2-msgs python3-rosgraph-msgs
)

. scripts/apt.sh
apt_install setup "${PACKAGES[@]}"

# ROS (roslaunch, rostest) needs "localhost" to resolve; a minimal system may have no /etc/hosts.
if ! getent hosts localhost >/dev/null 2>&1 && [ ! -e /etc/hosts ] && [ "$(id -u)" -eq 0 ]; then
  echo "setup: no /etc/hosts: writing one with localhost (ROS needs it)"
  printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' > /etc/hosts
fi
[ "${1:-}" = --packages ] && exit 0

echo "setup: building with colcon"
# ccache: a rebuild, or a fresh clone of a commit built before (CI), compiles only what changed.
. scripts/ccache.sh
# The library (root) and the ROS package nested in ros_wrapper/: name both, so that discovery
# finds the nested package after the first build too.
colcon build --base-paths . ros_wrapper --event-handlers console_cohesion+ \
  --cmake-args -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
