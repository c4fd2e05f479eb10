#!/usr/bin/env bash
# The README's main-job command: installs the system dependencies, builds only what the main job
# needs (the compiled engine and simulate_scenarios, in build/main), and runs the paper's Section V
# scenarios (Monte Carlo, UKF and EKF) and the sea on the embedded defaults; results land in
# ./results (or the folder given). ./scripts/test.sh builds everything else.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh --packages
export PATH=/usr/bin:$PATH
OUT=${1:-results}
. scripts/ccache.sh
# build/main sits as deep as colcon's build/usv_fusion, so that ccache shares their objects.
cmake -S . -B build/main -G Ninja -DCMAKE_BUILD_TYPE=Release -DUSV_FUSION_BUILD_TESTS=OFF \
  -DUSV_FUSION_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build build/main --target simulate_scenarios
# simulate_scenarios draws the figures itself (scripts/plot_results.py, Debian's python3-matplotlib).
./build/main/examples/simulate_scenarios --out "$OUT"
cat "$OUT/summary.md"
