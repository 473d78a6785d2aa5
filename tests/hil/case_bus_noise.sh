#!/usr/bin/env bash
# HIL: malformed frames, unknown IDs, extended frames and a cangen flood on the bus do not
# disturb the loop: the closed loop still reaches the attractor without a fault.
CASE=bus_noise
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump
start_sim --node 0 --node 1 --start-turns 0=1 --start-turns 1=-1 --watchdog-timeout-ms 200
flood_odrive  # case_lib.sh
sleep 0.3
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.5 --tolerance 0.1 --duration-s 20 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "faults: none" "$OUT.stream.out" || fail "a fault was latched"
grep -Eq "axis x \(node 0\): .*malformed [1-9]" "$OUT.stream.out" || fail "no malformed frame reached the streamer (the noise did not happen)"
grep -c "7A5#" "$OUT.log" | awk '{exit $1 < 100}' || fail "the flood was not on the bus"
note "pass"
