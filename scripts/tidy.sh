#!/usr/bin/env bash
# clang-tidy over the project's own translation units with the checked-in .clang-tidy:
# src/, examples/, test/ (fuzz targets included), bench/; the headers they include from
# include/usv_fusion/, src/, test/ and bench/ are checked through them (HeaderFilterRegex).
#   ./scripts/tidy.sh                  every translation unit
#   ./scripts/tidy.sh REGEX            only the files whose path from the top matches REGEX from its
#                                      start (e.g. '(src|examples)/' or 'test/fuzz/')
# Uses the compile commands of a configure-only folder build-tidy/ (nothing is built). Prints
# the findings once each (a header's finding repeats in every unit that includes it), a count
# per check, and fails when there is any. JOBS (default: nproc) runs that many clang-tidy at once.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
BUILD=${BUILD:-build-tidy}
JOBS=${JOBS:-$(nproc)}
filter=${1:-'(src|examples|test|bench)/'}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
root=$(pwd)
log="$BUILD/tidy.log"
t0=$(date +%s)
# run-clang-tidy takes the file regex as positional arguments; it exits non-zero only on a
# clang-tidy crash, so the findings are counted from the log (its colours stripped).
run-clang-tidy -p "$BUILD" -j "$JOBS" -quiet "^$root/($filter).*\.cpp$" >"$log" 2>&1 || {
  echo "tidy: run-clang-tidy failed; the end of $log:"
  tail -20 "$log"
  exit 2
}
# One line per finding: "path:line:col: warning: text [check]", unique.
sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -E '^/.*:[0-9]+:[0-9]+: (warning|error): .*\[[a-z0-9.,-]+\]$' | sed "s|^$root/||" | sort -u >"$BUILD/findings.txt" || true
n=$(wc -l <"$BUILD/findings.txt")
units=$(grep -cE '^[^ ]*clang-tidy(-[0-9]+)? ' "$log" || true)
echo "tidy: $units translation units in $(( $(date +%s) - t0 )) s; $n findings"
[ "$units" -gt 0 ] || { echo "tidy: no translation unit matched '$filter'"; exit 2; }
if [ "$n" -gt 0 ]; then
  cat "$BUILD/findings.txt"
  echo "tidy: by check:"
  sed -E 's/.*\[([a-z0-9.,-]+)\]$/\1/' "$BUILD/findings.txt" | sort | uniq -c | sort -rn
  exit 1
fi
echo "tidy: clean"
