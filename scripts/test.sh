#!/usr/bin/env bash
# The README's test command: installs, builds, runs every test suite (ctest via colcon).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
export PATH=/usr/bin:$PATH
# Both packages; the ROS package's ctest runs its rostest (a master, the nodes, the replay).
colcon test --base-paths . ros_wrapper --event-handlers console_direct+ --return-code-on-test-failure \
  --ctest-args --output-on-failure
colcon test-result --verbose
