#!/usr/bin/env bash
# HIL: the link check of `roam stream --robot`. The planar 3-link arm moves its tool from
# (0.62, 0.55) to (-0.5, 0.3); a post (tests/hil/arm_post_2d.json) stands where the forearm
# sweeps, away from the tool's own path, so the tool's avoidance does not see it. Asserted: the
# stream latches link-collision (exit 3), every drive confirms the stop, and — from the drives'
# own positions, checked independently — no link ever entered the post and no joint exceeded
# its limits: it stopped before.
# PROTOCOL=cia402 (case_cia402_arm_link_collision.sh): the same on CiA 402 drives.
CASE=${CASE:-arm_link_collision}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
ROBOT=$SRC/examples/robots/planar_3link.json
SCENE=$SRC/tests/hil/arm_post_2d.json
# Start q = (0.3, 0.6, 0.4) rad; 1.5915 motor turns per rad.
TURNS=(--start-turns 1=0.47746 --start-turns 2=0.95493 --start-turns 3=0.63662)
start_candump
start_arm "$PROTOCOL" --node 1 --node 2 --node 3 "${TURNS[@]}"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${ARM_OPTS[@]}" --iface vcan0 --robot "$ROBOT" --scene "$SCENE" \
  --rate-hz "$RATE_HZ" --tolerance 0.01 --duration-s 30 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (a latched fault)"
grep -q "faults: link-collision" "$OUT.stream.out" || fail "no link-collision fault"
grep -q "link-collision stops 1" "$OUT.stream.out" || fail "the arm's summary does not count the stop"
grep -q "^drives idle after stop: confirmed" "$OUT.stream.out" || fail "the drives did not confirm the stop"
"$BIN/roam-hil-check-arm" "$ROBOT" "$OUT.run.csv" --scene "$SCENE" >&2 \
  || fail "a link entered the post or a joint broke a limit before the stop"
note "pass"
