#!/usr/bin/env bash
# HIL (CiA 402): the learned Angle motion with the obstacles of examples/scenes/angle_obstacle.json
# in the way, streamed to two simulated CiA 402 drives: the path recorded from the drives' own
# positions (TPDO2) never enters them, and the same start without the obstacles would have.
CASE=cia402_obstacle
. "$(dirname "$0")/case_lib.sh"
use_shm
SCENE=$SRC/examples/scenes/angle_obstacle.json
learn_angle
"$BIN/roam" rollout --model "$OUT.model.json" --from -40,0 --dt 0.01 --steps 1500 --out "$OUT.free.csv" 2>/dev/null \
  || fail "roam rollout failed"
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.free.csv" --expect-below 1 >&2 || fail "without avoidance the path misses the obstacles: the case proves nothing"
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=-0.4 --start-turns 3=0
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --model "$OUT.model.json" \
  --obstacles "$SCENE" --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --tolerance 1.0 --duration-s 20 \
  --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.2
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
# As for ODrive: the obstacle itself is never entered; its margin may be cut a little by the
# drives' lag (reported, Γ ≥ MARGIN_MIN required there: case_lib.sh).
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.run.csv" --running-only --no-margin --expect-at-least 1 >&2 || fail "the path entered an obstacle"
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.run.csv" --running-only --expect-at-least "$MARGIN_MIN" >&2 || fail "the path cut deep into an obstacle's margin"
note "pass"
