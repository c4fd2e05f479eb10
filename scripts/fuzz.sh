#!/usr/bin/env bash
# libFuzzer targets (test/fuzz/), built with Debian's clang in build-fuzz/ with ASan and UBSan.
#   ./scripts/fuzz.sh --ci                  every target for FUZZ_SECONDS (default 60) s: what CI runs
#   ./scripts/fuzz.sh --long HOURS          the long run: HOURS shared among the targets, run one
#                                           after another (FUZZ_PARALLEL=N runs N at once)
#   ./scripts/fuzz.sh --runs N              every target until N executions (e.g. 10000000);
#                                           with --long, whichever comes first
#   ./scripts/fuzz.sh ... --only nmea,log   a subset of the targets
#   ./scripts/fuzz.sh ... --fast            libFuzzer without ASan/UBSan (build-fuzz-fast/, 3-100x the
#                                           executions per second: what reaches 10 M per target on a
#                                           small machine), then every unit of each grown corpus run
#                                           once under ASan + UBSan (build-fuzz/); the corpus is shared
# Seeds: test/fuzz/make_corpus.py (../shared/data/nmea/, test/data/, config/, regressions/).
# The corpus each target grows is kept in build-fuzz/corpus/<target>/ across runs. A crash, hang
# (> 10 s) or sanitizer report stops that target with its input in build-fuzz/artifacts/<target>/:
# check it in as test/fuzz/regressions/<target>/<name> and ctest replays it (fuzz_<target>_inputs).
# Every target's executions and speed are printed at the end; the script fails if any target found
# something.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
ASAN_BUILD=${BUILD:-build-fuzz}
BUILD=$ASAN_BUILD
CORPUS=$ASAN_BUILD/corpus
JOBS=${JOBS:-$(nproc)}
mode="" hours="" runs="" only="" fast=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ci) mode=ci ;;
    --long) mode=long; hours=${2:?--long needs HOURS}; shift ;;
    --runs) [ -n "$mode" ] || mode=runs; runs=${2:?--runs needs N}; shift ;;
    --only) only=${2:?--only needs a list}; shift ;;
    --fast) fast=1 ;;
    *) echo "usage: $0 --ci | --long HOURS | --runs N [--only t1,t2] [--fast]" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$mode" ] || { echo "usage: $0 --ci | --long HOURS | --runs N [--only t1,t2] [--fast]" >&2; exit 2; }

# Debian's clang and its libFuzzer runtime: installed here when missing (setup.sh does not need them).
. scripts/apt.sh
apt_install fuzz clang libclang-rt-14-dev
. scripts/ccache.sh
configure() {  # build folder, sanitizers
  cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
    -DUSV_FUSION_BUILD_FUZZERS=ON -DUSV_FUSION_FUZZ_SANITIZERS="$2" -DUSV_FUSION_BUILD_TESTS=OFF \
    -DUSV_FUSION_BUILD_EXAMPLES=OFF -DUSV_FUSION_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
}
configure "$ASAN_BUILD" address,undefined
if [ "$fast" -eq 1 ]; then
  BUILD=${FAST_BUILD:-build-fuzz-fast}
  configure "$BUILD" none
fi
targets=()
# The list is read whole first: `ninja ... | grep -q` under pipefail fails when grep stops reading
# early (ninja's SIGPIPE), which dropped the last-listed target (control) at random.
known=$(ninja -C "$BUILD" -t targets all 2>/dev/null)
for t in nmea log replay config control; do
  if [ -n "$only" ] && [[ ",$only," != *",$t,"* ]]; then continue; fi
  # A target is built only when its code exists (control: the daemon's src/usv_fusiond/command.hpp).
  if grep -q "^fuzz_$t:" <<<"$known"; then targets+=("$t"); fi
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz: no targets" >&2; exit 2; }
t0=$(date +%s)
ninja -C "$BUILD" -j"$JOBS" "${targets[@]/#/fuzz_}"
[ "$fast" -eq 0 ] || ninja -C "$ASAN_BUILD" -j"$JOBS" "${targets[@]/#/fuzz_}"
echo "fuzz: build took $(( $(date +%s) - t0 )) s"

rm -rf "$BUILD/seeds"
/usr/bin/python3 test/fuzz/make_corpus.py "$BUILD/seeds"

# Longest input per target: long enough for a few seconds of a dense log, short enough to stay fast.
max_len() { case "$1" in replay) echo 3072 ;; control) echo 1024 ;; *) echo 4096 ;; esac; }

export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
run_one() {  # target
  local t=$1
  mkdir -p "$CORPUS/$t" "$BUILD/artifacts/$t" "$BUILD/logs"
  local log="$BUILD/logs/$t.log" start rc=0
  start=$(date +%s)
  "$BUILD/test/fuzz/fuzz_$t" "$CORPUS/$t" "$BUILD/seeds/$t" "${limit[@]}" -max_len="$(max_len "$t")" \
    -timeout="${FUZZ_TIMEOUT:-25}" -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$t/" >"$log" 2>&1 || rc=$?
  local secs=$(( $(date +%s) - start ))
  local execs cov
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
  local found
  found=$(ls "$BUILD/artifacts/$t" 2>/dev/null | wc -l)
  printf 'fuzz: %-8s %12s executions in %6d s (%s/s), coverage %s, corpus %d, exit %d, artifacts %d\n' \
    "$t" "${execs:-?}" "$secs" "$(( ${execs:-0} / (secs > 0 ? secs : 1) ))" "${cov:-?}" \
    "$(ls "$CORPUS/$t" | wc -l)" "$rc" "$found" | tee -a "$BUILD/logs/summary.txt"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $t FAILED; the last lines of $log:"
    tail -40 "$log"
    return 1
  fi
  if [ "$fast" -eq 1 ]; then  # what the fast run found, once more under the sanitizers
    local alog="$BUILD/logs/$t.asan.log" arc=0
    mkdir -p "$ASAN_BUILD/artifacts/$t"
    "$ASAN_BUILD/test/fuzz/fuzz_$t" "$CORPUS/$t" -runs=0 -max_len="$(max_len "$t")" -timeout="${FUZZ_TIMEOUT:-25}" \
      -rss_limit_mb=2048 -artifact_prefix="$ASAN_BUILD/artifacts/$t/" >"$alog" 2>&1 || arc=$?
    printf 'fuzz: %-8s corpus of %d units replayed under ASan + UBSan: exit %d\n' "$t" "$(ls "$CORPUS/$t" | wc -l)" "$arc" |
      tee -a "$BUILD/logs/summary.txt"
    if [ "$arc" -ne 0 ]; then
      echo "fuzz: $t FAILED under ASan + UBSan; the last lines of $alog:"
      tail -40 "$alog"
      return 1
    fi
  fi
}

limit=()
case "$mode" in
  ci) limit=(-max_total_time="${FUZZ_SECONDS:-60}") ;;
  long) limit=(-max_total_time="$(awk -v h="$hours" -v n="${#targets[@]}" -v p="${FUZZ_PARALLEL:-1}" \
                 'BEGIN { printf "%d", h * 3600 * p / n }')") ;;
esac
[ -z "$runs" ] || limit+=(-runs="$runs")
mkdir -p "$BUILD/logs"
echo "fuzz: $mode run of ${targets[*]} (${limit[*]}) on $(date -u +%Y-%m-%dT%H:%MZ)" | tee -a "$BUILD/logs/summary.txt"
failed=0
if [ "${FUZZ_PARALLEL:-1}" -gt 1 ]; then
  pids=()
  for t in "${targets[@]}"; do
    run_one "$t" & pids+=($!)
    while [ "$(jobs -rp | wc -l)" -ge "$FUZZ_PARALLEL" ]; do sleep 5; done
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
else
  for t in "${targets[@]}"; do run_one "$t" || failed=1; done
fi
[ "$failed" -eq 0 ] && echo "fuzz: all targets clean" || echo "fuzz: FOUND PROBLEMS (see above)"
exit "$failed"
