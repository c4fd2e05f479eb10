#!/usr/bin/env bash
# Line and branch coverage of include/ and src/ by the whole test suite, with gcovr,
# in its own build folder build-cov/ (gcc --coverage -O0).
#   ./scripts/coverage.sh            configure, build, run ctest, report
#   ./scripts/coverage.sh --report   report again from the last run's data
#   CMAKE_ARGS=-DUSV_FUSION_STRICT=ON ./scripts/coverage.sh   extra configure arguments
# Prints the totals for include/ + src/ and for the core (include/usv_fusion/ outside sim/ and
# eval/), the files of the core by line coverage (worst first), and writes
# build-cov/coverage/index.html (per line) and build-cov/coverage/summary.json.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
BUILD=${BUILD:-build-cov}
JOBS=${JOBS:-$(nproc)}
root=$(pwd)
# gcovr is not among setup.sh's packages (the README's commands do not need it): install it before
# the long instrumented build, or say why not.
if ! command -v gcovr >/dev/null; then
  . scripts/apt.sh
  apt_install coverage gcovr || true
  command -v gcovr >/dev/null || { echo "coverage: gcovr is needed (apt-get install gcovr)" >&2; exit 1; }
fi
if [ "${1:-}" != "--report" ]; then
  . scripts/ccache.sh
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DUSV_FUSION_COVERAGE=ON \
    -DUSV_FUSION_BUILD_BENCHMARKS=OFF "${launcher[@]}" ${CMAKE_ARGS:-} >/dev/null
  ninja -C "$BUILD" -j"$JOBS"
  find "$BUILD" -name '*.gcda' -delete
  ctest --test-dir "$BUILD" -j"$JOBS" --output-on-failure || echo "coverage: some tests failed (coverage still reported)"
fi
mkdir -p "$BUILD/coverage"
common=(--root "$root" --object-directory "$BUILD" --exclude-unreachable-branches --exclude-throw-branches
        --exclude-lines-by-pattern '.*(assert|ADD_FAILURE|std::abort)\(.*')
echo "coverage: include/ and src/"
# (gcovr 5.2, Debian bookworm: --print-summary, no --txt-summary)
gcovr "${common[@]}" --filter "$root/include/" --filter "$root/src/" --print-summary \
  --html-details "$BUILD/coverage/index.html" --json-summary-pretty --json-summary "$BUILD/coverage/summary.json" \
  --txt "$BUILD/coverage/all.txt" | grep -E '^(lines|branches):'
gcovr "${common[@]}" --filter "$root/include/" --filter "$root/src/" --branches --txt "$BUILD/coverage/branches.txt" >/dev/null
echo "coverage: branches (include/ and src/): $(tail -n 2 "$BUILD/coverage/branches.txt" | head -n 1)"
echo "coverage: core, include/usv_fusion/ outside sim/ and eval/"
gcovr "${common[@]}" --filter "$root/include/usv_fusion/" --exclude "$root/src/sim/include/usv_fusion/sim/" \
  --exclude "$root/src/sim/include/usv_fusion/eval/" --sort-percentage --txt "$BUILD/coverage/core.txt" >/dev/null
cat "$BUILD/coverage/core.txt"
gcovr "${common[@]}" --filter "$root/include/usv_fusion/" --exclude "$root/src/sim/include/usv_fusion/sim/" \
  --exclude "$root/src/sim/include/usv_fusion/eval/" --branches --txt "$BUILD/coverage/core_branches.txt" >/dev/null
echo "coverage: core branches: $(tail -n 2 "$BUILD/coverage/core_branches.txt" | head -n 1)"
