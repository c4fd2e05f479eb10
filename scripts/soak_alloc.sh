#!/usr/bin/env bash
# soak_alloc.sh: counts usv_fusiond's heap allocations per task while it runs at the nominal
# sensor rates with a JSON client and a reader of the NMEA feed: a malloc counter (LD_PRELOAD,
# built here from the C source below) is armed after a warm-up and read after DURATION seconds.
# No STATUS is sent in that window (STATUS builds its reply on the heap, by design).
#   scripts/soak_alloc.sh [BUILD_DIR] [DURATION_S]      defaults: build-dev 10
set -euo pipefail
export PATH=/usr/bin:$PATH
BUILD=${1:-build-dev}
DURATION=${2:-10}
OUT=$(mktemp -d /tmp/usv_alloc.XXXXXX)
cat > "$OUT/shim.c" <<'EOF'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
static void* (*real_malloc)(size_t);
static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
static volatile int armed;
static long totals[32];
static char names[32][16];
static int n;
void* malloc(size_t s) {
  if (!real_malloc) real_malloc = (void* (*)(size_t))dlsym(RTLD_NEXT, "malloc");
  if (armed) {
    char nm[16] = {0};
    pthread_getname_np(pthread_self(), nm, sizeof nm);
    pthread_mutex_lock(&mu);
    int i;
    for (i = 0; i < n; i++) if (!strcmp(names[i], nm)) break;
    if (i == n && n < 32) strcpy(names[n++], nm);
    if (i < 32) totals[i]++;
    pthread_mutex_unlock(&mu);
  }
  return real_malloc(s);
}
static void toggle(int sig) {  /* SIGUSR1: arm; again: disarm and print "thread count" lines */
  (void)sig;
  armed = !armed;
  if (armed) return;
  char b[64];
  int k = snprintf(b, sizeof b, "allocations:\n");
  write(2, b, (size_t)k);
  for (int i = 0; i < n; i++) { k = snprintf(b, sizeof b, "  %-14s %ld\n", names[i], totals[i]); write(2, b, (size_t)k); }
}
__attribute__((constructor)) static void init(void) { signal(SIGUSR1, toggle); }
EOF
gcc -O2 -shared -fPIC -o "$OUT/shim.so" "$OUT/shim.c" -ldl -lpthread

"$BUILD/examples/sensor_emulator" --pty --gps "$OUT/gps" --compass "$OUT/compass" --imu "$OUT/imu" \
  --duration $((DURATION + 20)) 2> "$OUT/emu.err" &
EMU=$!
for f in gps compass imu; do for _ in $(seq 100); do [ -e "$OUT/$f" ] && break; sleep 0.1; done; done
LD_PRELOAD="$OUT/shim.so" "$BUILD/src/daemon/usv_fusiond" --gps "$OUT/gps" --compass "$OUT/compass" --imu "$OUT/imu" \
  --listen 127.0.0.1:0 --nmea-listen 127.0.0.1:0 --port-file "$OUT/port" --status off --autostart \
  --record "$OUT/rec.log" 2> "$OUT/daemon.err" &
D=$!
for _ in $(seq 100); do [ -s "$OUT/port" ] && break; sleep 0.1; done
PORT=$(sed -n 1p "$OUT/port"); FEED=$(sed -n 2p "$OUT/port")
"$BUILD/examples/control_client" --connect "127.0.0.1:$PORT" "STREAM json" "sleep $((DURATION + 10))" > /dev/null 2>&1 &
C=$!
/usr/bin/python3 -c "
import socket, time
s = socket.create_connection(('127.0.0.1', $FEED)); t = time.time()
while time.time() - t < $DURATION + 10: s.recv(65536)
" &
P=$!
sleep 5
kill -USR1 "$D"; sleep "$DURATION"; kill -USR1 "$D"; sleep 0.5
kill -TERM "$D"; wait "$D" || true
kill "$EMU" "$C" "$P" 2>/dev/null || true
wait 2>/dev/null || true
echo "soak_alloc.sh: heap allocations by task in $DURATION s at nominal rates (a task not listed made none):"
sed -n '/^allocations:/,/^usv_fusiond:/p' "$OUT/daemon.err" | grep -v '^usv_fusiond:' | tail -n +2
rm -rf "$OUT"
