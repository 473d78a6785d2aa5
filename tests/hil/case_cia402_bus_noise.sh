#!/usr/bin/env bash
# HIL (CiA 402): unknown IDs, extended frames, RTRs and malformed frames on the IDs the master
# listens to (TPDOs and heartbeat of the wrong length) flood the bus; the closed loop still
# reaches the attractor without a fault, and the malformed frames are counted. (The flood is
# half the ODrive case's and the drives' RPDO timer 300 ms: the VM's one emulated CPU runs the
# generators, the drives and the master at once.)
CASE=cia402_bus_noise
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=-1
flood_cia402
sleep 0.3
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 \
  --scene "$SRC/examples/scenes/ellipse_2d.json" --rate-hz "$RATE_HZ" --turns-per-unit 0.5 --tolerance 0.1 \
  --duration-s 20 --rpdo-timeout-ms 300 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.2
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "faults: none" "$OUT.stream.out" || fail "a fault was latched"
grep -Eq "axis x \(node 2\): .*malformed [1-9]" "$OUT.stream.out" || fail "no malformed frame reached the master (the noise did not happen)"
frames | awk '$2=="7A5" {n++} END {exit n < 100}' || fail "the flood was not on the bus"
note "pass"
