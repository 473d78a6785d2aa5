#!/usr/bin/env bash
# HIL: a drive stops sending heartbeats → the stream stops and latches (exit 3) within 3
# heartbeat periods (300 ms) of the last heartbeat, measured on the bus (kernel timestamps):
# last heartbeat of node 1 → the streamer's Set_Axis_State(IDLE) to node 1.
CASE=heartbeat_loss
. "$(dirname "$0")/case_lib.sh"
start_candump
start_sim --node 0 --node 1 --start-turns 0=1 --start-turns 1=1 --watchdog-timeout-ms 200 \
  --fault heartbeat-stop --fault-node 1 --fault-after-s "$FAULT_AFTER_S"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 10 > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.3
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: heartbeat-lost" "$OUT.stream.out" || fail "no heartbeat-lost fault"
# the streamer's IDLE command to node 1 (ID 0x027, data 01000000) after the last heartbeat 0x021
frames | awk '
  $2=="021" { last=$1 }
  $2=="027" && $3=="01000000" && last != "" { d=$1-last; printf "last heartbeat -> IDLE command: %.3f s\n", d > "/dev/stderr"; found=1; exit (d > 0.300) }
  END { if (!found) exit 2 }' || fail "the stop came later than 300 ms after the last heartbeat, or not at all"
# node 0 was stopped too: Set_Input_Vel(0) then IDLE
frames | awk '$2=="007" && $3=="01000000" {f=1} END {exit !f}' || fail "node 0 was not idled"
note "pass"
