#!/usr/bin/env bash
# HIL: `roam stream --robot` with a scene whose obstacle lies on the straight way from the start
# to the attractor, one simulated drive per joint. ARM=planar3 (default): the planar 3-link arm
# (examples/robots/planar_3link.json, nodes 1-3) and examples/scenes/arm_planar_2d.json;
# ARM=ur5 (case_arm_ur5_scene.sh): the 6-axis UR5 (examples/robots/ur5.json, nodes 1-6) in 3D
# with examples/scenes/arm_ur5_3d.json. Asserted from the log of the drives' own positions
# (roam-hil-check-arm: FK and the link geometry computed independently of the streamer): the
# tool reaches the attractor, never enters the obstacle, no link enters it, no joint exceeds its
# limits; and the straight path would have entered it (the case proves something).
# PROTOCOL=cia402 (case_cia402_arm_*scene.sh): the same on CiA 402 drives.
CASE=${CASE:-arm_scene}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
if [ "${ARM:-planar3}" = ur5 ]; then
  ROBOT=$SRC/examples/robots/ur5.json
  SCENE=$SRC/examples/scenes/arm_ur5_3d.json
  ATTRACTOR=-0.3,-0.45,0.2
  NODES=(--node 1 --node 2 --node 3 --node 4 --node 5 --node 6)
  # Start q = (0, -1.2, 1.5, -1.87, -1.57, 0) rad (elbow up, the tool at (-0.62, -0.11, 0.29));
  # 16.075 motor turns per rad (101:1 gears): 20 turns/s is 1.24 rad/s at the joint.
  TURNS=(--start-turns 2=-19.28958 --start-turns 3=24.11197 --start-turns 4=-30.05959 --start-turns 5=-25.23720)
  SPEED=(--max-vel-turns-per-s 20 --max-accel-turns-per-s2 200)
  SIM_SPEED=(--vel-limit-turns-per-s 40 --accel-limit-turns-per-s2 400)  # odrive (cia402: from the master)
  # Six drives at 2/5 of the usual rate (200 Hz): six CiA 402 drives answering every SYNC with
  # two TPDOs at 500 Hz would need more than a real 1 Mbit/s bus carries (about 9,500 frames/s).
  RATE_HZ=$((RATE_HZ * 2 / 5))
else
  ROBOT=$SRC/examples/robots/planar_3link.json
  SCENE=$SRC/examples/scenes/arm_planar_2d.json
  ATTRACTOR=-0.3,0.5
  NODES=(--node 1 --node 2 --node 3)
  # Start q = (0.2, 0.9, 0.6) rad: the tool at (0.502, 0.545); 1.5915 motor turns per rad.
  TURNS=(--start-turns 1=0.31831 --start-turns 2=1.43239 --start-turns 3=0.95493)
  SPEED=()
  SIM_SPEED=()
fi
[ "$PROTOCOL" = cia402 ] && SIM_SPEED=()  # a CiA 402 drive's limits come from the master (0x607F, 0x6083)
start_candump
start_arm "$PROTOCOL" "${NODES[@]}" "${TURNS[@]}" "${SIM_SPEED[@]}"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${ARM_OPTS[@]}" --iface vcan0 --robot "$ROBOT" --scene "$SCENE" "${SPEED[@]}" \
  --rate-hz "$RATE_HZ" --tolerance 0.01 --duration-s 30 --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
grep -q "^final tool position" "$OUT.stream.out" || fail "no tool position reported"
"$BIN/roam-hil-check-arm" "$ROBOT" "$OUT.run.csv" --scene "$SCENE" --attractor "$ATTRACTOR" --tolerance 0.02 --expect-blocked >&2 \
  || fail "the arm's run broke a limit, entered the obstacle or missed the attractor"
note "pass"
