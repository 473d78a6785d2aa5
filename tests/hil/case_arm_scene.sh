#!/usr/bin/env bash
# HIL: `roam stream --robot` on a planar 3-link arm (examples/robots/planar_3link.json, one
# simulated drive per joint, nodes 1-3) with the scene examples/scenes/arm_planar_2d.json: a
# circle on the straight way from the start to the attractor. Asserted from the log of the
# drives' own positions (roam-hil-check-arm: FK and the link geometry computed independently):
# the tool reaches the attractor, never enters the obstacle, no link enters it, no joint
# exceeds its limits; and the straight path would have entered it (the case proves something).
# PROTOCOL=cia402 (case_cia402_arm_scene.sh): the same on CiA 402 drives.
CASE=${CASE:-arm_scene}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
ROBOT=$SRC/examples/robots/planar_3link.json
SCENE=$SRC/examples/scenes/arm_planar_2d.json
# Start q = (0.2, 0.9, 0.6) rad: the tool at (0.502, 0.545); 1.5915 motor turns per rad.
TURNS=(--start-turns 1=0.31831 --start-turns 2=1.43239 --start-turns 3=0.95493)
# The straight line from the start to the attractor, sampled: it crosses the obstacle.
awk 'BEGIN { for (i = 0; i <= 100; ++i) { u = i / 100; printf "%s%f,%f\n", (i ? "" : "x,y\n"), 0.502337 + u * (-0.802337), 0.545163 + u * (-0.045163) } }' \
  > "$OUT.straight.csv"
"$BIN/roam-hil-min-gamma" "$SCENE" "$OUT.straight.csv" --expect-below 1 >&2 \
  || fail "the straight path misses the obstacle: the case proves nothing"
start_candump
if [ "$PROTOCOL" = cia402 ]; then
  start_sim --protocol cia402 --node 1 --node 2 --node 3 "${TURNS[@]}"
  OPTS=(--protocol cia402 "${CIA_VM_OPTS[@]}" --master-node 100)
else
  start_sim --node 1 --node 2 --node 3 "${TURNS[@]}" --watchdog-timeout-ms 200
  OPTS=()
fi
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${OPTS[@]}" --iface vcan0 --robot "$ROBOT" --scene "$SCENE" \
  --rate-hz "$RATE_HZ" --tolerance 0.01 --duration-s 30 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "^final tool position" "$OUT.stream.out" || fail "no tool position reported"
"$BIN/roam-hil-check-arm" "$ROBOT" "$OUT.run.csv" --scene "$SCENE" --attractor -0.3,0.5 --tolerance 0.02 >&2 \
  || fail "the arm's run broke a limit, entered the obstacle or missed the attractor"
note "pass"
