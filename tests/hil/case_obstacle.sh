#!/usr/bin/env bash
# HIL: the learned Angle motion with the obstacles of examples/scenes/angle_obstacle.json in the
# way: the streamed path (from the log of the drives' own positions) never enters them, and
# the same start without the obstacles would have (so they are in the way).
CASE=obstacle
. "$(dirname "$0")/case_lib.sh"
SCENE=$SRC/examples/scenes/angle_obstacle.json
learn_angle
"$BIN/roam" rollout --model "$OUT.model.json" --from -40,0 --dt 0.01 --steps 1500 --out "$OUT.free.csv" 2>/dev/null \
  || fail "roam rollout failed"
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.free.csv" --expect-below 1 >&2 || fail "without avoidance the path misses the obstacles: the case proves nothing"
start_candump
start_sim --node 0 --node 1 --start-turns 0=-0.4 --start-turns 1=0 --watchdog-timeout-ms 200
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --model "$OUT.model.json" --obstacles "$SCENE" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --tolerance 1.0 --duration-s 20 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
# The obstacle itself is never entered (Γ ≥ 1 without the margin); the margin (the clearance
# the field keeps) may be cut a little by the drives' lag: report it, require Γ ≥ MARGIN_MIN there.
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.run.csv" --running-only --no-margin --expect-at-least 1 >&2 || fail "the path entered an obstacle"
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.run.csv" --running-only --expect-at-least "$MARGIN_MIN" >&2 || fail "the path cut deep into an obstacle's margin"
note "pass"
