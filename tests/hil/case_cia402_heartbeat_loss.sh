#!/usr/bin/env bash
# HIL (CiA 402): drive 3 stops sending heartbeats → the stream stops and latches (exit 3)
# within 3 heartbeat periods (300 ms; 0x1017 = 100 ms) of its last heartbeat, measured on the
# bus (kernel timestamps): last 0x703 heartbeat → the streamer's quick stop (RPDO1 0x0002) to
# node 3; node 2 is stopped too (disarmed: 0x07, 0x06, NMT pre-op).
CASE=cia402_heartbeat_loss
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=1 \
  --fault heartbeat-stop --fault-node 3 --fault-after-s "$FAULT_AFTER_S"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 10 > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.3
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: heartbeat-lost" "$OUT.stream.out" || fail "no heartbeat-lost fault"
grep -q "injected fault heartbeat-stop" "$OUT.sim.err" || fail "the fault was not injected"
frames | awk '$2=="703" {last=$1}
  $2=="203" && $3=="020003" && last != "" { d=$1-last; printf "last heartbeat -> quick stop: %.3f s\n", d > "/dev/stderr"; found=1; exit (d > 0.300) }
  END { if (!found) exit 2 }' || fail "the stop came later than 300 ms after the last heartbeat, or not at all"
# node 2 was stopped too (the streamer stops every drive on a fault: target 0, disable
# operation 0x07, shutdown 0x06, NMT pre-op) and got no non-zero target after that
last=$(frames | awk '$2=="703" {t=$1} END {print t}')
frames | awk '$1 > last && $2=="202" && ($3=="070003" || $3=="020003") {f=1} END {exit !f}' last="$last" \
  || fail "node 2 was not stopped"
frames | awk '$1 > last && $2=="202" && ($3=="070003" || $3=="020003") {s=1} s && $2=="302" && $3!="0000000000000000" {bad=1} END {exit bad}' \
  last="$last" || fail "node 2 got a non-zero target after the stop"
note "pass"
