# case_lib.sh — shared by the HIL case scripts (sourced). Runs inside scripts/vcan-run.sh, on
# vcan0, as root. Usage of a case: case_NAME.sh BIN_DIR ARTIFACT_DIR SOURCE_DIR
#   BIN_DIR       where roam and roam-hil-min-gamma are
#   ARTIFACT_DIR  where <case>.log (candump -L) and the outputs go (kept after the run)
#   SOURCE_DIR    the repository (example scenes)
set -u
BIN=$1
ART=$2
SRC=$3
CASE=${CASE:?}
LASA=${ROAM_LASA_DIR:-$SRC/../shared/datasets/lasa}
mkdir -p "$ART"
OUT=$ART/$CASE
rm -f "$OUT".*
PIDS=()
# The streamer's host watchdog (--setpoint-timeout-ms, 100 ms by default) latches when a cycle
# comes that late. Under software emulation on a busy 2-core machine the whole VM stalls for
# 100-200 ms now and then; the cases test other things (the watchdog has its unit tests), so
# they allow 500 ms.
STREAM_VM_OPTS=(--setpoint-timeout-ms 500)
# ODrive: roam stream sends Set_Limits on every arm — the velocity limit (--max-vel-turns-per-s)
# and the current limit together — and requires the current limit (the simulator ignores it).
case $CASE in *cia402*) ;; *) STREAM_VM_OPTS+=(--current-limit-a 10) ;; esac
# ROAM_HIL_SANITIZED=1 (the sanitize tier sets it): roam is built with ASan + UBSan and runs 2-4
# times slower, in the VM's emulation, on one emulated CPU it shares with the simulated drives
# and cangen. The cases make the same checks, with room for that: the streamer runs at 250 Hz
# instead of 500, the cangen floods are a quarter as dense (FLOOD_X multiplies their gaps), and
# the bound on how far the drives' lag may cut into an obstacle's margin is Γ ≥ 0.95 instead of
# 0.96 (the obstacle itself is never entered, in both tiers), and injected drive faults come
# FAULT_AFTER_S = 5 s after the simulator starts instead of 3. (Either way after the streamer
# has started, which takes about a second in the VM, and configured and armed the drives: a
# CiA 402 drive rebooting during its configuration is rightly no fault.) The teaching hand of
# teach and repeat starts PLAY_DELAY_S = 6 s after the simulator instead of 4: a sanitized
# roam record once took over 2.5 s to start listening and missed the first 0.8 s of a
# demonstration. The latency bounds stay.
# EXIT_S: how much longer than the release binary a sanitized roam may take to exit after its
# summary: LeakSanitizer's scan at exit, 0.35-0.48 s in the VM on a loaded machine (1 s).
# Sanitized, the CiA 402 drives' RPDO event timer is 300 ms (CIA_VM_OPTS, for the cases that do
# not set it) instead of 100: a 180 ms stall of the VM at the start of streaming fired it once.
if [ "${ROAM_HIL_SANITIZED:-0}" = 1 ]; then
  RATE_HZ=250 FLOOD_X=4 MARGIN_MIN=0.95 FAULT_AFTER_S=5 PLAY_DELAY_S=6 EXIT_S=1
  CIA_VM_OPTS=(--rpdo-timeout-ms 300)
else
  # 0.96: the one-scale Angle model passes the ellipse's margin 1.8–2.1% inside it at 500 Hz and
  # at 250 Hz alike (0.979–0.984 measured, loaded and quiet; the ideal rollout keeps 1.058): the
  # drives' response, not the rate — 0.98 sat on that figure. The obstacle itself: Γ ≥ 1.
  RATE_HZ=500 FLOOD_X=1 MARGIN_MIN=0.96 FAULT_AFTER_S=3 PLAY_DELAY_S=4 EXIT_S=0
  CIA_VM_OPTS=()
fi

fail() { echo "HIL $CASE: FAIL: $*" >&2; exit 1; }
note() { echo "HIL $CASE: $*" >&2; }
cleanup() {
  for p in "${PIDS[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
# gap MS: a cangen gap (-g) of MS milliseconds, stretched by FLOOD_X
gap() { echo $(($1 * FLOOD_X)); }
# wait_for SECONDS CMD...: poll CMD every 0.1 s until it succeeds (0) or SECONDS pass (1); for
# start-up, which takes longer for the sanitized binaries than a fixed sleep would allow
wait_for() {
  local tries=$(($1 * 10))
  shift
  until "$@"; do
    tries=$((tries - 1))
    [ "$tries" -gt 0 ] || return 1
    sleep 0.1
  done
}

# flood_odrive / flood_cia402: the cangen flood of the bus-noise cases and the soak, in the
# background: unknown standard IDs (random data and length), extended random IDs, and malformed
# frames on the IDs the streamer listens to (never a valid frame of its nodes). The CiA 402
# flood is half as dense: the VM's one emulated CPU runs the generators, drives and master.
flood_odrive() {  # nodes 0, 1
  cangen vcan0 -g "$(gap 1)" -I 7A5 -L r -D r > /dev/null 2>&1 & PIDS+=($!)
  cangen vcan0 -g "$(gap 1)" -e -L r > /dev/null 2>&1 & PIDS+=($!)
  cangen vcan0 -g "$(gap 5)" -I 009 -L 3 > /dev/null 2>&1 & PIDS+=($!)   # Encoder_Estimates is 8 bytes
  cangen vcan0 -g "$(gap 5)" -I 021 -L 5 > /dev/null 2>&1 & PIDS+=($!)   # a heartbeat is 8 bytes
  cangen vcan0 -g "$(gap 10)" -I 029 -R > /dev/null 2>&1 & PIDS+=($!)    # an RTR
}
flood_cia402() {  # node 2
  cangen vcan0 -g "$(gap 2)" -I 7A5 -L r -D r > /dev/null 2>&1 & PIDS+=($!)
  cangen vcan0 -g "$(gap 2)" -e -L r > /dev/null 2>&1 & PIDS+=($!)
  cangen vcan0 -g "$(gap 5)" -I 182 -L 5 > /dev/null 2>&1 & PIDS+=($!)   # TPDO1 is 3 bytes
  cangen vcan0 -g "$(gap 5)" -I 282 -L 3 > /dev/null 2>&1 & PIDS+=($!)   # TPDO2 is 8 bytes
  cangen vcan0 -g "$(gap 10)" -I 702 -L 2 > /dev/null 2>&1 & PIDS+=($!)  # a heartbeat is 1 byte
  cangen vcan0 -g "$(gap 10)" -I 182 -R > /dev/null 2>&1 & PIDS+=($!)
}

start_candump() {
  candump -L vcan0 > "$OUT.log" 2>/dev/null &
  PIDS+=($!)
  sleep 0.2
}
# start_sim ARGS...: roam drive-sim on vcan0 in the background (stderr → $OUT.sim.err); returns
# once it is on the bus (its first line; the sanitized binary can take over a second to get
# there) and has sent its boot-up messages, so that the streamer never sees those
start_sim() {
  "$BIN/roam" drive-sim --iface vcan0 "$@" > "$OUT.sim.out" 2> "$OUT.sim.err" &
  SIM=$!
  PIDS+=($SIM)
  wait_for 20 grep -q "^roam drive-sim: " "$OUT.sim.err" || fail "roam drive-sim did not start: $(head -c 300 "$OUT.sim.err")"
  sleep 0.3
}
# start_two_drives PROTOCOL: two simulated drives at 1 turn (odrive: nodes 0, 1 with a 200 ms
# watchdog; cia402: nodes 2, 3) and AXES, the matching `roam stream` options
start_two_drives() {
  if [ "$1" = cia402 ]; then
    start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=1
    AXES=(--protocol cia402 "${CIA_VM_OPTS[@]}" --axis x=2 --axis y=3)
  else
    start_sim --node 0 --node 1 --start-turns 0=1 --start-turns 1=1 --watchdog-timeout-ms 200
    AXES=(--axis x=0 --axis y=1)
  fi
}
# start_arm PROTOCOL ARGS...: the simulated drives of an arm (ARGS: --node/--robot,
# --start-turns, ...; odrive: with a 200 ms watchdog) and ARM_OPTS, the matching `roam stream`
# options (cia402: the master on node 100, off the example arms' nodes 1-6). ARM_OPTS allows a
# heartbeat 600 ms late (ARM_HEARTBEAT_OPTS): three to six simulated drives in one process share
# the VM's one emulated CPU with the streamer, and on a loaded host their heartbeats come late
# now and then; the arm cases test the arm, the heartbeat timing has its own cases. For the same
# reason the CiA 402 drives' own timeouts (the RPDO timer and the master-heartbeat consumer,
# tested by the cia402 fault cases) are 1 s there: a starved VM missed the 300 ms consumer.
ARM_HEARTBEAT_OPTS=(--heartbeat-timeout-ms 600)
ARM_CIA402_TIMEOUTS=(--rpdo-timeout-ms 1000 --master-heartbeat-timeout-ms 1000)
start_arm() {
  local protocol=$1
  shift
  if [ "$protocol" = cia402 ]; then
    start_sim --protocol cia402 "$@"
    ARM_OPTS=(--protocol cia402 "${ARM_CIA402_TIMEOUTS[@]}" --master-node 100 "${ARM_HEARTBEAT_OPTS[@]}")
  else
    start_sim "$@" --watchdog-timeout-ms 200
    ARM_OPTS=("${ARM_HEARTBEAT_OPTS[@]}")
  fi
}
# check_recording PLAYED RECORDED N TOL: the N demonstrations of RECORDED (demo,t,x,y) against
# the PLAYED ones: each has −20 % / +10 samples of its played duration × 100 Hz, starts and ends
# within TOL (task units) of the played start and end, and there is no demonstration N+1.
check_recording() {
  awk -F, -v count="$3" -v tol="$4" 'FNR == 1 { next }
  FILENAME == ARGV[1] { k = $1; if (!(k in pn)) { psx[k] = $3; psy[k] = $4; pt0[k] = $2 } pn[k]++; pex[k] = $3; pey[k] = $4; pt1[k] = $2; next }
  { k = $1; if (!(k in n)) { sx[k] = $3; sy[k] = $4 } n[k]++; ex[k] = $3; ey[k] = $4 }
  function off(a, b, c, d) { return sqrt((a - c) ^ 2 + (b - d) ^ 2) }
  END {
    for (k = 1; k <= count; k++) {
      want = (pt1[k] - pt0[k]) * 100
      printf "demo %d: %d samples (played %.0f), start off by %.5f, end off by %.5f\n", k, n[k], want,
             off(sx[k], sy[k], psx[k], psy[k]), off(ex[k], ey[k], pex[k], pey[k]) > "/dev/stderr"
      if (n[k] < 0.8 * want || n[k] > want + 10) bad = 1
      if (off(sx[k], sy[k], psx[k], psy[k]) > tol || off(ex[k], ey[k], pex[k], pey[k]) > tol) bad = 1
    }
    if ((count + 1) in n) bad = 1
    exit bad
  }' "$1" "$2"
}
stop_sim() {
  kill -TERM "$SIM" 2>/dev/null
  wait "$SIM" 2>/dev/null
}
# learn_angle: the LASA Angle model (demos 1-4), learned here, never committed
learn_angle() {
  [ -f "$LASA/Angle.mat" ] || fail "LASA dataset not found at $LASA (set ROAM_LASA_DIR)"
  "$BIN/roam" learn --lasa "$LASA/Angle.mat" --demos 1,2,3,4 --subsample 2 --out "$OUT.model.json" \
    > /dev/null 2>&1 || fail "roam learn failed"
}
# frames [TAG]: the candump -L lines of $OUT.log (or of run TAG's $OUT.TAG.log),
# (secs.usecs) vcan0 ID#DATA → "secs ID DATA"
frames() {
  local log=$OUT.log
  [ -n "${1:-}" ] && log=$OUT.$1.log
  awk '{gsub(/[()]/,"",$1); split($3,a,"#"); print $1, a[1], a[2]}' "$log"
}
# ---- CiA 402 (case_cia402_*.sh) ----
# h2d for awk programs (mawk has no strtonum): awk "$AWK_H2D"' ... h2d("1A") ...'
AWK_H2D='function h2d(h,  i, v) { v = 0; h = toupper(h); for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789ABCDEF", substr(h, i, 1)) - 1; return v }'
# statuswords NODE: "time statusword enabled" per TPDO1 (0x180+NODE) in the log; statusword in
# hex, enabled 1 when the 402 state is Operation enabled (statusword & 0x6F == 0x27)
statuswords() {
  local id
  id=$(printf '%03X' $((0x180 + $1)))
  frames | awk "$AWK_H2D"' $2 == id { sw = h2d(substr($3, 3, 2) substr($3, 1, 2)); printf "%s %04X %d\n", $1, sw, (sw % 128 - (int(sw % 128 / 16) % 2) * 16) == 39 }' id="$id"
}
# cob NODE BASE: the COB-ID BASE+NODE as candump prints it (3 hex digits)
cob() { printf '%03X' $(($2 + $1)); }
# start_candump_big: start_candump with an 8 MiB socket receive buffer (candump -r): in the VM
# candump is starved for whole streaming bursts and the default buffer drops most frames
start_candump_big() {
  candump -L -r 8388608 vcan0 > "$OUT.log" 2>/dev/null &
  PIDS+=($!)
  sleep 0.2
}
# use_shm: keep this case's files (candump log, sim and stream outputs) in /dev/shm while it
# runs and copy them to ARTIFACT_DIR at exit: in the VM, ARTIFACT_DIR is a 9p share and writes
# to it can stall a process for 100+ ms on a loaded host. Call right after sourcing.
use_shm() {
  SHM_DIR=$(mktemp -d /dev/shm/roam-hil.XXXXXX) || fail "no /dev/shm"
  OUT=$SHM_DIR/$CASE
  trap 'cleanup; cp -f "$SHM_DIR"/* "$ART"/ 2>/dev/null; rm -rf "$SHM_DIR"' EXIT
}
