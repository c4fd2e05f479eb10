#!/usr/bin/env bash
# The README's test command: installs, builds, runs every test suite (ctest via colcon).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
export PATH=/usr/bin:$PATH
# ROS resolves this machine's host name for its URIs; a fresh machine (or a chroot) may not know it.
getent hosts "$(hostname)" >/dev/null 2>&1 || export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
# Both packages; the ROS package's ctest runs its rostest (a master, the nodes, the replay).
colcon test --base-paths . ros_wrapper --event-handlers console_direct+ --return-code-on-test-failure \
  --ctest-args --output-on-failure
colcon test-result --verbose
