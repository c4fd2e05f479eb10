#!/usr/bin/env bash
# Every benchmark in one run, written to one JSON file:
#   - our Google Benchmark programs (bench/: bench_nmea, bench_ukf, bench_engine), every repetition;
#   - the peer comparisons on the same files, from the library's simulator (bench/peers/make_stream):
#       our framer + decoder  vs the Rust `nmea` crate (cargo, crates.io) and pynmea2 (PyPI),
#         on the mixed stream (GGA/RMC/HDG/VNYMR at 1/1/10/50 Hz) and on its GGA + RMC, the types
#         both parse (the crate knows neither HDG nor VNYMR);
#       our paper UKF          vs FilterPy 2.0.0 (PyPI) on the same model, noise and steps;
#   - fuse_log end to end on a large generated log, in sentences per second, with one thread
#     (per CPU second) and with two (--threads 2: per wall second); and with two threads built for
#     this CPU (-DUSV_FUSION_NATIVE=ON, in $BUILD-native; USV_FUSION_BENCH_NATIVE=0 skips it),
#     whose CSV must be the portable build's, byte for byte.
# Rates are per CPU second of the process (Google Benchmark's default; the peers measure their
# own process CPU time), so other work on the machine does not tilt the ratios; wall-clock
# figures are kept in the JSON too.
#   ./scripts/bench_all.sh [REPETITIONS]      (default 10) -> build-peers/results/bench_all.json
#   ./scripts/bench_all.sh --peers-only [REPS] the peer comparisons and fuse_log only, without
#                                              bench_nmea / bench_ukf / bench_engine (minutes less)
# Builds in build-bench/ (Release); the Rust harness and a Python venv live in build-peers/.
# Nothing fetched is kept in the tree. Needs cargo and network access to crates.io and PyPI once.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH:$HOME/.cargo/bin
peers_only=0
if [ "${1:-}" = "--peers-only" ]; then peers_only=1; shift; fi
REPS=${1:-10}
BUILD=${BUILD:-build-bench}
PEERS=${PEERS:-build-peers}
JOBS=${JOBS:-$(nproc)}
OUT="$PEERS/results"
mkdir -p "$OUT" "$PEERS/data"

. scripts/ccache.sh
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DUSV_FUSION_BUILD_TESTS=OFF "${launcher[@]}" >/dev/null
ours=(bench_nmea bench_ukf bench_engine)
[ "$peers_only" -eq 0 ] || ours=()
ninja -C "$BUILD" -j"$JOBS" "${ours[@]}" bench_peer_decoder bench_peer_ukf make_stream fuse_log
native=${USV_FUSION_BENCH_NATIVE:-1}
if [ "$native" = 1 ]; then
  cmake -S . -B "$BUILD-native" -G Ninja -DCMAKE_BUILD_TYPE=Release -DUSV_FUSION_NATIVE=ON \
    -DUSV_FUSION_BUILD_TESTS=OFF -DUSV_FUSION_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
  ninja -C "$BUILD-native" -j"$JOBS" fuse_log
fi

echo "bench_all: writing the streams"
"$BUILD/bench/peers/make_stream" "$PEERS/data" > "$OUT/streams.json"
cat "$OUT/streams.json"

echo "bench_all: building the Rust harness (nmea crate)"
mkdir -p "$PEERS/rust_nmea"
cp bench/peers/rust_nmea/Cargo.toml "$PEERS/rust_nmea/"
cp -r bench/peers/rust_nmea/src "$PEERS/rust_nmea/"
(cd "$PEERS/rust_nmea" && cargo build --release -q)
cargo_pkgid=$(cd "$PEERS/rust_nmea" && cargo pkgid nmea 2>/dev/null || echo "nmea")

echo "bench_all: Python venv (pynmea2, FilterPy 2.0.0)"
[ -x "$PEERS/venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$PEERS/venv"
"$PEERS/venv/bin/python" -c "import filterpy, pynmea2" 2>/dev/null ||
  "$PEERS/venv/bin/pip" install -q filterpy==2.0.0 pynmea2==1.19.0

gb=(--benchmark_repetitions="$REPS" --benchmark_out_format=json)
# Results of an earlier run must not pass for this one's.
for b in bench_nmea bench_ukf bench_engine bench_peer_decoder bench_peer_ukf; do rm -f "$OUT/$b.json"; done
for b in "${ours[@]}"; do
  echo "bench_all: $b"
  "$BUILD/bench/$b" "${gb[@]}" --benchmark_out="$OUT/$b.json" >/dev/null
done
for b in bench_peer_decoder bench_peer_ukf; do
  echo "bench_all: $b"
  USV_PEER_DATA="$PEERS/data" "$BUILD/bench/peers/$b" "${gb[@]}" --benchmark_out="$OUT/$b.json" >/dev/null
done
for f in mixed common; do
  echo "bench_all: Rust nmea crate, $f"
  "$PEERS/rust_nmea/target/release/usv_peer_nmea" "$PEERS/data/$f.nmea" "$REPS" > "$OUT/rust_nmea_$f.json"
  echo "bench_all: pynmea2, $f"
  "$PEERS/venv/bin/python" bench/peers/pynmea2_bench.py "$PEERS/data/$f.nmea" "$REPS" > "$OUT/pynmea2_$f.json"
done
echo "bench_all: FilterPy"
"$PEERS/venv/bin/python" bench/peers/filterpy_ukf.py "$PEERS/data/ukf_steps.csv" "$(( REPS < 5 ? REPS : 5 ))" > "$OUT/filterpy.json"

echo "bench_all: fuse_log end to end, one thread, two, and two built for this CPU, alternately"
lines=$(wc -l < "$PEERS/data/fuse_log.log")
variants=(1 2)
[ "$native" = 1 ] && variants+=(native_2)
rm -f "$OUT"/fuse_log_times*.txt
for _ in $(seq "$REPS"); do  # wall, user and system seconds of each run
  for v in "${variants[@]}"; do
    times="$OUT/fuse_log_times_$v.txt" build="$BUILD" th=${v#native_}
    [ "$v" = 1 ] && times="$OUT/fuse_log_times.txt"
    [ "$v" = native_2 ] && build="$BUILD-native"
    /usr/bin/time -f "%e %U %S" -a -o "$times" "$build/examples/fuse_log" --threads "$th" \
      --input "$PEERS/data/fuse_log.log" --output "$PEERS/fuse_log_$v.csv" 2> "$PEERS/fuse_log_$v.summary"
  done
done
cmp -s "$PEERS/fuse_log_1.csv" "$PEERS/fuse_log_2.csv" || { echo "bench_all: fuse_log's CSV differs with two threads" >&2; exit 1; }
if [ "$native" = 1 ] && ! cmp -s "$PEERS/fuse_log_1.csv" "$PEERS/fuse_log_native_2.csv"; then
  echo "bench_all: fuse_log's CSV differs in the build for this CPU" >&2
  exit 1
fi

/usr/bin/python3 bench/peers/summarize.py "$OUT" "$lines" "$cargo_pkgid" > "$OUT/bench_all.md"
cat "$OUT/bench_all.md"
echo "bench_all: wrote $OUT/bench_all.json and $OUT/bench_all.md"
