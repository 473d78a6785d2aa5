#!/usr/bin/env bash
# HIL: `roam record` when the teaching goes wrong, three runs on two simulated drives.
#  1. A drive holding torque (another controller put it in closed loop / Operation enabled) is
#     refused before anything is recorded: exit 3 naming the node, --out not written, and the
#     recorder never switched it off (it is still powered after).
#  2. Heartbeat loss after the first demonstration: exit 3, "heartbeat lost", and --out holds
#     the first demonstration (the one in progress is discarded).
#  3. SIGINT in the middle of the second demonstration: exit 0, --out holds two, the second cut
#     where the signal came (kept: longer than --min-demo-s).
# PROTOCOL=cia402 (case_cia402_record_faults.sh) runs the same on CiA 402 drives (nodes 2, 3).
CASE=${CASE:-record_faults}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
use_shm
# Two 2D demonstrations like case_record.sh's first two: from (-30, 10) in 2 s, (-20, -25) in 2.5 s.
awk 'BEGIN {
  print "demo,t,x,y"
  split("-30 -20", x0, " "); split("10 -25", y0, " "); split("2.0 2.5", T, " ")
  for (k = 1; k <= 2; k++) {
    n = T[k] * 100
    for (i = 0; i <= n; i++) { u = i / n; s = u * u * u * (10 - 15 * u + 6 * u * u); printf "%d,%.2f,%.6f,%.6f\n", k, i / 100, x0[k] * (1 - s), y0[k] * (1 - s) }
  }
}' > "$OUT.play.csv"
if [ "$PROTOCOL" = cia402 ]; then
  NODES=(--protocol cia402 --node 2 --node 3) AXES=(--protocol cia402 --axis x=2 --axis y=3) PLAY=(--play-axis x=2 --play-axis y=3)
  FAULT_NODE=3
else
  NODES=(--node 0 --node 1) AXES=(--axis x=0 --axis y=1) PLAY=(--play-axis x=0 --play-axis y=1)
  FAULT_NODE=1
fi
start_candump
record() {  # record TAG [options]: roam record on the two drives, output in $OUT.TAG.*
  local tag=$1
  shift
  "$BIN/roam" record --iface vcan0 "${AXES[@]}" --turns-per-unit 0.01 --start-speed 3 --heartbeat-timeout-ms 500 \
    --feedback-timeout-ms 500 --out "$OUT.$tag.csv" "$@" > "$OUT.$tag.out" 2>&1
}
demos_in() { awk -F, 'FNR > 1 { d[$1] = 1 } END { n = 0; for (k in d) n++; print n }' "$1"; }

# ---- 1. a drive holding torque ----
start_sim "${NODES[@]}" --start-turns "$FAULT_NODE=0.1"
if [ "$PROTOCOL" = cia402 ]; then  # 0x6040 by SDO: shutdown, switch on, enable operation
  for cw in 06 07 0F; do cansend vcan0 "603#2B406000${cw}000000"; sleep 0.05; done
else
  cansend vcan0 027#08000000  # Set_Axis_State(CLOSED_LOOP_CONTROL) to node 1
fi
sleep 0.3
record powered --duration-s 5
rc=$?
stop_sim
cat "$OUT.powered.out" >&2
[ $rc -eq 3 ] || fail "1: roam record exited $rc with a powered drive, expected 3"
grep -q "roam record: error: node $FAULT_NODE: the drive holds torque" "$OUT.powered.out" || fail "1: the powered drive was not named"
[ ! -e "$OUT.powered.csv" ] || fail "1: --out written although nothing was recorded"
if [ "$PROTOCOL" = cia402 ]; then
  grep -q "^node 3: operation enabled" "$OUT.sim.out" || fail "1: the recorder switched the drive off: $(cat "$OUT.sim.out")"
else
  grep -q "^node 1: CLOSED_LOOP_CONTROL" "$OUT.sim.out" || fail "1: the recorder switched the drive off: $(cat "$OUT.sim.out")"
fi

# ---- 2. heartbeat loss after the first demonstration (it ends at 6 s, the second starts at 7.5 s) ----
start_sim "${NODES[@]}" --play "$OUT.play.csv" "${PLAY[@]}" --play-turns-per-unit 0.01 --play-start-delay-s 4 \
  --play-pause-s 1.5 --fault heartbeat-stop --fault-node "$FAULT_NODE" --fault-after-s 7.3
record lost --duration-s 30
rc=$?
stop_sim
cat "$OUT.lost.out" >&2
[ $rc -eq 3 ] || fail "2: roam record exited $rc after heartbeat loss, expected 3"
grep -q "roam record: error: node $FAULT_NODE: heartbeat lost" "$OUT.lost.out" || fail "2: no heartbeat-lost error"
[ -e "$OUT.lost.csv" ] || fail "2: the demonstration recorded before the loss was not written"
[ "$(demos_in "$OUT.lost.csv")" = 1 ] || fail "2: expected 1 demonstration in the file, got $(demos_in "$OUT.lost.csv")"

# ---- 3. SIGINT in the middle of the second demonstration (7.5 s .. 10 s; 0.8 s after the
# recorder saw it start: the third "started", after the first and the lift to its start) ----
start_sim "${NODES[@]}" --play "$OUT.play.csv" "${PLAY[@]}" --play-turns-per-unit 0.01 --play-start-delay-s 4 \
  --play-pause-s 1.5
# (roam itself in the background, not a function's subshell: the signal must reach it)
"$BIN/roam" record --iface vcan0 "${AXES[@]}" --turns-per-unit 0.01 --start-speed 3 --heartbeat-timeout-ms 500 \
  --feedback-timeout-ms 500 --out "$OUT.interrupted.csv" --duration-s 30 > "$OUT.interrupted.out" 2>&1 &
REC=$!
PIDS+=($REC)
third_start() { [ "$(grep -c ': demo [0-9]* started' "$OUT.interrupted.out")" -ge 3 ]; }
wait_for 20 third_start || fail "3: the recorder did not see the second demonstration start: $(cat "$OUT.interrupted.out")"
sleep 0.8
kill -INT "$REC"
wait "$REC"
rc=$?
stop_sim
cat "$OUT.interrupted.out" >&2
[ $rc -eq 0 ] || fail "3: roam record exited $rc after SIGINT, expected 0"
grep -q "roam record: stopped: signal .* 2 demonstrations" "$OUT.interrupted.out" || fail "3: not stopped by the signal with 2 demonstrations"
[ "$(demos_in "$OUT.interrupted.csv")" = 2 ] || fail "3: expected 2 demonstrations in the file"
# the second was cut: it does not reach the end (0, 0)
awk -F, '$1 == 2 { x = $3; y = $4 } END { exit !(sqrt(x * x + y * y) > 1) }' "$OUT.interrupted.csv" \
  || fail "3: the second demonstration was not cut by the signal"
"$BIN/roam" learn --csv "$OUT.interrupted.csv" --out "$OUT.model.json" > /dev/null 2>&1 || fail "3: roam learn refused the file"
note "pass"
