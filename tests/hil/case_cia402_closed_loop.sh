#!/usr/bin/env bash
# HIL (CiA 402): closed loop on a learned LASA model (Angle) over vcan, two simulated CiA 402
# drives (nodes 2, 3) and the CANopen master of `roam stream --protocol cia402`: reaches the
# attractor, stops cleanly (NMT pre-operational confirmed by heartbeat), no fault.
CASE=cia402_closed_loop
. "$(dirname "$0")/case_lib.sh"
use_shm
learn_angle
start_candump_big
# start (-40, 0) in task units (mm), 0.01 turn per unit → (-0.4, 0) turns
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=-0.4 --start-turns 3=0
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --model "$OUT.model.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --tolerance 1.0 --duration-s 20 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.2
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "faults: none" "$OUT.stream.out" || fail "faults latched"
grep -q "drives idle after stop: confirmed" "$OUT.stream.out" || fail "drives not pre-operational after the stop"
# the drives' own view: no error, not Operation enabled, NMT pre-operational, within 0.01 turn of 0
awk '/^node [23]:/ { if ($0 !~ /NMT pre-operational error 0x0 /) bad=1; for (i = 1; i <= NF; i++) if ($i == "pos") { p = $(i+1); if (p < -0.01 || p > 0.01) bad=1 } }
     END { exit bad }' "$OUT.sim.out" || fail "drive not stopped at the attractor without error: $(cat "$OUT.sim.out")"
grep -q "operation enabled" "$OUT.sim.err" || fail "the drives never reached Operation enabled"
frames | awk '$2=="302" {n++} END {exit n < 100}' || fail "fewer than 100 RPDO2 (target velocity) frames to node 2 on the bus"
frames | awk '$2=="080" {n++} END {exit n < 100}' || fail "fewer than 100 SYNCs on the bus"
# the stop sequence on the bus for node 2: target 0, disable operation 0x07, shutdown 0x06, NMT pre-op
frames | awk '$2=="202" && $3=="070003" {a=1} a && $2=="202" && $3=="060003" {b=1} b && $2=="000" && $3=="8002" {c=1} END {exit !c}' \
  || fail "no clean stop sequence (0x07, 0x06, NMT pre-op) for node 2"
note "pass"
