#!/usr/bin/env bash
# The whole test suite a second time, under AddressSanitizer + UndefinedBehaviorSanitizer
# in its own build folder build-asan/, built with warnings as errors
# (USV_FUSION_STRICT). Any report aborts the test that made it.
#   ./scripts/sanitize.sh            configure, build everything, run ctest
#   ./scripts/sanitize.sh -R engine  extra arguments go to ctest
#   TARGETS="test_log fuzz_log_inputs" ./scripts/sanitize.sh -R log   build only those targets
# Needs what scripts/setup.sh installs. JOBS (default: nproc) sets the build parallelism.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
BUILD=${BUILD:-build-asan}
JOBS=${JOBS:-$(nproc)}
. scripts/ccache.sh

# Debug: assertions (ours and Eigen's) stay on; the option adds -O1 -g1 and the sanitizers, and
# compiles the engines once (USV_FUSION_EXTERN_TEMPLATES). STRICT (default ON) adds
# USV_FUSION_STRICT (-Wconversion -Wshadow -Werror on the project's own code).
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DUSV_FUSION_SANITIZE=ON -DUSV_FUSION_STRICT="${STRICT:-ON}" \
  -DUSV_FUSION_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
t0=$(date +%s)
# shellcheck disable=SC2086
ninja -C "$BUILD" -j"$JOBS" ${TARGETS:-}
t1=$(date +%s)
echo "sanitize: build took $((t1 - t0)) s"

export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" "$@"
t2=$(date +%s)
echo "sanitize: ctest took $((t2 - t1)) s"
