#!/usr/bin/env bash
# soak.sh: usv_fusiond for an hour at ten times the nominal sensor rates (GPS 10 Hz, compass
# 100 Hz, IMU 500 Hz), with control clients coming and going and one sensor replugged every
# minute (round robin). It samples the daemon's resident memory, open descriptors and CPU every
# 10 s, and checks at the end that every sentence the emulator wrote was received and recorded.
# Not part of CI.
#
#   scripts/soak.sh [BUILD_DIR] [DURATION_S]        defaults: build-dev 3600
#   SOAK_DIR=/tmp/soak scripts/soak.sh build 600    (a 10-minute run into a chosen directory)
#
# Output in $SOAK_DIR (default: a new /tmp/usv_soak.XXXXXX): samples.csv, status_end.json,
# emu.json, daemon.err, rec.log, and summary.txt (also printed). Exit status 0 when every check holds.
set -euo pipefail
export PATH=/usr/bin:$PATH

BUILD=${1:-build-dev}
DURATION=${2:-3600}
OUT=${SOAK_DIR:-$(mktemp -d /tmp/usv_soak.XXXXXX)}
mkdir -p "$OUT"
DAEMON=$BUILD/src/daemon/usv_fusiond
EMU=$BUILD/examples/sensor_emulator
CLIENT=$BUILD/examples/control_client
for b in "$DAEMON" "$EMU" "$CLIENT"; do
  [ -x "$b" ] || { echo "soak.sh: $b not built (ninja -C $BUILD usv_fusiond sensor_emulator control_client)" >&2; exit 2; }
done
# Run copies, so that a rebuild during the soak does not change what is being soaked.
mkdir -p "$OUT/bin"
cp "$DAEMON" "$EMU" "$CLIENT" "$OUT/bin/"
DAEMON=$OUT/bin/usv_fusiond; EMU=$OUT/bin/sensor_emulator; CLIENT=$OUT/bin/control_client
echo "soak.sh: $DURATION s into $OUT"

head -c 24 /dev/urandom | base64 | tr -d '/+=' > "$OUT/token"
chmod 600 "$OUT/token"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# The sensors: scenario 2 at 10x the rates, looped with a new seed each time, one replug a minute.
"$EMU" --pty --gps "$OUT/gps" --compass "$OUT/compass" --imu "$OUT/imu" --scenario 2 --rate-scale 10 --loop \
  --duration $((DURATION + 30)) --replug-every 60 --replug-gap 2 --stats "$OUT/emu.json" 2> "$OUT/emu.err" &
EMU_PID=$!; PIDS+=($EMU_PID)
for f in gps compass imu; do for _ in $(seq 100); do [ -e "$OUT/$f" ] && break; sleep 0.1; done; done

"$DAEMON" --gps "$OUT/gps" --compass "$OUT/compass" --imu "$OUT/imu" --listen 127.0.0.1:0 --port-file "$OUT/port" \
  --token-file "$OUT/token" --record "$OUT/rec.log" --status off --max-clients 32 --idle-timeout 20 --client-buffer 16384 \
  > "$OUT/daemon.out" 2> "$OUT/daemon.err" &
DAEMON_PID=$!; PIDS+=($DAEMON_PID)
for _ in $(seq 100); do [ -s "$OUT/port" ] && break; sleep 0.1; done
ADDR=127.0.0.1:$(cat "$OUT/port")
client() { "$CLIENT" --connect "$ADDR" --token-file "$OUT/token" "$@"; }
client START > /dev/null

END=$(( $(date +%s) + DURATION ))
# Clients coming and going: streams of either format at various rates, GET/STATUS pollers, and a
# client that asks for a stream and never reads it (the daemon must drop it).
(
  while [ "$(date +%s)" -lt "$END" ]; do
    case $((RANDOM % 6)) in
      0) client "STREAM json 10" "sleep $((RANDOM % 20 + 1))" QUIT > /dev/null 2>&1 & ;;
      1) client "STREAM nmea" "sleep $((RANDOM % 20 + 1))" QUIT > /dev/null 2>&1 & ;;
      2) client "STREAM json" "sleep $((RANDOM % 10 + 1))" > /dev/null 2>&1 & ;;   # closes without QUIT
      3) client GET STATUS GET QUIT > /dev/null 2>&1 & ;;
      4) /usr/bin/python3 - "$ADDR" "$(cat "$OUT/token")" <<'EOF' > /dev/null 2>&1 &
import socket, sys, time
host, port = sys.argv[1].rsplit(":", 1)
s = socket.socket(); s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096); s.connect((host, int(port)))
s.sendall(("AUTH %s\nSTREAM nmea\n" % sys.argv[2]).encode())
time.sleep(40)   # never reads
EOF
         ;;
      5) client "STREAM json 1" "sleep $((RANDOM % 30 + 1))" QUIT > /dev/null 2>&1 & ;;
    esac
    sleep $((RANDOM % 4 + 1))
  done
) &
CHURN_PID=$!; PIDS+=($CHURN_PID)

# Samples: time, RSS, descriptors, threads, CPU ticks, lines received so far.
TICK=$(getconf CLK_TCK)
echo "t_s,rss_kb,fds,threads,cpu_s,clients" > "$OUT/samples.csv"
T0=$(date +%s)
while [ "$(date +%s)" -lt "$END" ] && kill -0 "$DAEMON_PID" 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' /proc/$DAEMON_PID/status)
  thr=$(awk '/Threads/ {print $2}' /proc/$DAEMON_PID/status)
  fds=$(ls /proc/$DAEMON_PID/fd | wc -l)
  cpu=$(awk -v tick="$TICK" '{printf "%.2f", ($14 + $15) / tick}' /proc/$DAEMON_PID/stat)
  cl=$(client STATUS 2>/dev/null | sed -n 's/.*"connected":\([0-9]*\),"dropped_slow".*/\1/p' | head -1)
  echo "$(( $(date +%s) - T0 )),$rss,$fds,$thr,$cpu,${cl:-}" >> "$OUT/samples.csv"
  sleep 10
done

kill "$CHURN_PID" 2>/dev/null || true
# Once the last clients have gone (a never-reading one lives 40 s), the descriptors left.
for _ in $(seq 60); do
  [ "$(client STATUS 2>/dev/null | sed -n 's/.*"connected":\([0-9]*\),"dropped_slow".*/\1/p' | head -1)" = "1" ] && break
  sleep 1
done
echo "$(ls /proc/$DAEMON_PID/fd | wc -l)" > "$OUT/fds_end"
kill -TERM "$EMU_PID"; wait "$EMU_PID" || true      # the emulator drains, then writes its final counts
sleep 1
client STATUS | grep "^OK {" | sed "s/^OK //" > "$OUT/status_end.json"
kill -TERM "$DAEMON_PID"; DAEMON_RC=0; wait "$DAEMON_PID" || DAEMON_RC=$?
trap - EXIT

/usr/bin/python3 - "$OUT" "$DAEMON_RC" <<'EOF' | tee "$OUT/summary.txt"
import csv, json, re, sys
out, rc = sys.argv[1], int(sys.argv[2])
emu = json.load(open(out + "/emu.json"))
st = json.load(open(out + "/status_end.json"))
rows = list(csv.DictReader(open(out + "/samples.csv")))
ok = True
def check(cond, msg):
    global ok
    print(("ok    " if cond else "FAIL  ") + msg)
    ok = ok and cond
dur = int(rows[-1]["t_s"]) if rows else 0
print(f"soak: {dur} s at 10x nominal rates, {emu['records']} sentences due, daemon exit {rc}")
warm = [r for r in rows if int(r["t_s"]) >= 120] or rows
rss = [int(r["rss_kb"]) for r in warm]; fds = [int(r["fds"]) for r in warm]
# Descriptors other than client sockets. The sample's own STATUS connection is counted among the
# clients but opened after the descriptors were counted: the daemon's own are base + 1.
base = [int(r["fds"]) - int(r["clients"] or 0) + 1 for r in warm]
t = [int(r["t_s"]) for r in warm]
n = len(t); mt = sum(t) / n; mr = sum(rss) / n
slope = sum((a - mt) * (b - mr) for a, b in zip(t, rss)) / max(1e-9, sum((a - mt) ** 2 for a in t))
print(f"RSS after warm-up: first {rss[0]} kB, last {rss[-1]} kB, min {min(rss)}, max {max(rss)}; trend {slope*3600:+.0f} kB/h")
print(f"descriptors after warm-up: first {fds[0]}, last {fds[-1]}, min {min(fds)}, max {max(fds)};"
      f" without client sockets: first {base[0]}, last {base[-1]}, min {min(base)}, max {max(base)}")
cpu = float(rows[-1]["cpu_s"]) - float(rows[0]["cpu_s"]); span = int(rows[-1]["t_s"]) - int(rows[0]["t_s"])
print(f"CPU: {cpu:.1f} s over {span} s = {100*cpu/max(1,span):.2f} % of one core")
check(max(rss) - rss[0] < 2048, "resident memory flat (max - first after warm-up < 2 MiB)")
fds_end = int(open(out + "/fds_end").read())
print(f"descriptors at the end, with no client left: {fds_end} (first sample without client sockets: {base[0]})")
check(max(base) - min(base) <= 2 and fds_end <= base[0] + 1,  # (+1: the last STATUS socket may not be closed yet)
      "no descriptor leak (besides client sockets: within 2 throughout; at the end as at the start)")
devs = {d["role"]: d for d in st["devices"]}
total = 0
for role, p in emu["ports"].items():
    d = devs[role]
    total += p["sentences"]
    print(f"{role}: written {p['sentences']}, received {d['lines']} (queued {d['forwarded']}, discarded {d['discarded_stopped']},"
          f" overflow {d['queue_overflows']}), not sent while unplugged {p['skipped_unplugged']}, dropped (port full) {p['dropped_full']},"
          f" replugs {p['replugs']}, reconnects {d['reconnects']}, partial at disconnect {d['framing_errors']['partial_at_disconnect']}")
    check(d["lines"] == p["sentences"], f"{role}: every sentence written was received")
    check(d["forwarded"] + d["discarded_stopped"] + d["queue_overflows"] == d["lines"], f"{role}: received = queued + discarded + overflowed")
    check(d["reconnects"] == p["replugs"], f"{role}: one reconnect per replug")
f = st["fusion"]
q = sum(d["forwarded"] for d in devs.values())
check(f["decoder"]["accepted_total"] + f["decoder"]["rejected_total"] == f["lines"] == q, "fusion: every queued line decoded or rejected")
check(f["replay"]["samples"] == f["engine"]["samples"], "engine: every sample counted")
err = open(out + "/daemon.err").read()
m = re.search(r"recorded (\d+) sentences .*\((\d+) record overflows, (\d+) write errors", err)
in_file = sum(1 for l in open(out + "/rec.log") if l and not l.startswith("#"))
check(m is not None and int(m.group(1)) == in_file, f"record: {in_file} sentences in the file, as the daemon counted")
check(m is not None and int(m.group(1)) + int(m.group(2)) >= q, "record: every queued line recorded or counted as overflow")
c = st["clients"]
print(f"clients: accepted {c['accepted']}, slow dropped {c['dropped_slow']}, idle closed {c['timed_out']}, busy {c['rejected_busy']}, stream lines {c['stream_lines']}")
for tk in st["tasks"]:
    print(f"task {tk['name']:<12} PL{tk['pl']} {tk['policy']:<11} runs {tk['activations']:>9}  exec mean {tk['exec_mean_us']:7.1f} us"
          f"  max {tk['exec_max_us']:8.1f} us  response max {tk['response_max_us']:9.1f} us  misses {tk['deadline_misses']}")
check(rc == 0, "daemon exited cleanly")
print("soak: PASS" if ok else "soak: FAIL")
sys.exit(0 if ok else 1)
EOF
