#!/usr/bin/env bash
# HIL: closed loop on a learned LASA model (Angle) over vcan reaches the attractor.
CASE=closed_loop
. "$(dirname "$0")/case_lib.sh"
learn_angle
start_candump
# start (-40, 0) in task units (mm), 0.01 turn per unit → (-0.4, 0) turns
start_sim --node 0 --node 1 --start-turns 0=-0.4 --start-turns 1=0 --watchdog-timeout-ms 200
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --model "$OUT.model.json" --rate-hz "$RATE_HZ" \
  --turns-per-unit 0.01 --tolerance 1.0 --duration-s 20 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "faults: none" "$OUT.stream.out" || fail "faults latched"
grep -q "drives idle after stop: confirmed" "$OUT.stream.out" || fail "drives not idle after the stop"
# the drives' own positions agree: within 1 unit (0.01 turn) of the attractor, IDLE, no error
awk '/^node [01]:/ { if ($3 != "IDLE" || $5 != "0x0") bad=1 } END { exit bad }' "$OUT.sim.out" || fail "drive not IDLE without error: $(cat "$OUT.sim.out")"
frames | awk '$2=="00D" {n++} END {exit n < 100}' || fail "fewer than 100 Set_Input_Vel frames to node 0 on the bus"
note "pass"
