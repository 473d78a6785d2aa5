#!/usr/bin/env bash
# HIL: kinesthetic teaching on a planar 3-link arm (examples/robots/planar_3link.json) over
# vcan. `roam drive-sim --robot --play` moves the idle simulated joints so that the tool follows
# three demonstrations (inverse kinematics, joint limits enforced), `roam record --robot` records
# the tool path (forward kinematics of the drives' own positions), `roam learn --csv` learns it.
# Asserted: exactly three demonstrations; each one's sample count within -20 % / +10 samples of
# its played duration × 100 Hz; its start and end within 5 mm of the played ones; the arm could
# reach every point and no joint hit an end stop; with --scene, the simulator reports the link
# that enters the small obstacle placed on the first demonstration's path; the recorder sent
# nothing that could move a drive.
# PROTOCOL=cia402 (case_cia402_record_robot.sh) runs the same on CiA 402 drives (the master on
# node 10: the robot file's drives are nodes 1, 2, 3).
CASE=${CASE:-record_robot}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
use_shm
ROBOT=$SRC/examples/robots/planar_3link.json
# Three minimum-jerk tool paths (m) to (0.6, 0.2) with a sideways bump of 5 cm, 100 Hz; and a
# scene with a 3 cm circle on the first path's midpoint.
awk -v scene="$OUT.scene.json" 'BEGIN {
  print "demo,t,x,y"
  split("0.2 0.7 0.3", x0, " "); split("0.6 -0.3 -0.4", y0, " "); split("2.0 2.5 1.5", T, " ")
  for (k = 1; k <= 3; k++) {
    dx = 0.6 - x0[k]; dy = 0.2 - y0[k]; l = sqrt(dx * dx + dy * dy); nx = -dy / l; ny = dx / l
    n = T[k] * 100
    for (i = 0; i <= n; i++) {
      u = i / n; s = u * u * u * (10 - 15 * u + 6 * u * u); b = 0.05 * sin(3.141592653589793 * s)
      printf "%d,%.2f,%.6f,%.6f\n", k, i / 100, x0[k] + s * dx + b * nx, y0[k] + s * dy + b * ny
      if (k == 1 && i == n / 2) { mx = x0[k] + s * dx + b * nx; my = y0[k] + s * dy + b * ny }
    }
  }
  printf "{\"dimension\": 2, \"dynamics\": {\"type\": \"linear\", \"attractor\": [0.6, 0.2]},\n" > scene
  printf " \"obstacles\": [{\"shape\": \"ellipse\", \"center\": [%.6f, %.6f], \"semi_axes\": [0.03, 0.03]}]}\n", mx, my > scene
}' > "$OUT.play.csv"
if [ "$PROTOCOL" = cia402 ]; then
  start_candump_big
  SIM=(--protocol cia402) REC=(--protocol cia402 --master-node 10)
else
  start_candump
  SIM=() REC=()
fi
start_sim "${SIM[@]}" --robot "$ROBOT" --scene "$OUT.scene.json" --play "$OUT.play.csv" --play-start-delay-s 4 \
  --play-pause-s 1.5
"$BIN/roam" record --iface vcan0 "${REC[@]}" --robot "$ROBOT" --rate-hz 100 --rest-s 0.5 --demos 3 --duration-s 40 \
  --heartbeat-timeout-ms 500 --feedback-timeout-ms 500 --out "$OUT.demos.csv" > "$OUT.record.out" 2>&1
rc=$?
sleep 0.3
stop_sim
cat "$OUT.record.out" >&2
grep "play\|link\|end stop\|reach" "$OUT.sim.err" >&2
[ $rc -eq 0 ] || fail "roam record exited $rc"
grep -q "roam record: stopped: --demos reached .* 3 demonstrations" "$OUT.record.out" || fail "not 3 demonstrations"
check_recording "$OUT.play.csv" "$OUT.demos.csv" 3 0.005 || fail "recorded demonstrations do not match the played ones"
grep -q "link collision: a link of the arm entered an obstacle" "$OUT.sim.err" || fail "the link entering the obstacle was not reported"
! grep -q "end stop\|cannot reach" "$OUT.sim.err" || fail "a joint hit its end stop, or the arm could not reach the path"
if [ "$PROTOCOL" = cia402 ]; then
  frames | awk '$2 ~ /^[23]0[123]$/ { n++ } END { exit n > 0 }' || fail "an RPDO went to a drive"
  ! grep -qi "operation enabled" "$OUT.sim.err" || fail "a drive reached Operation enabled"
else
  frames | awk '$2 != "021" && $2 != "029" && $2 != "041" && $2 != "049" && $2 != "061" && $2 != "069" { print; n++ } END { exit n > 0 }' \
    || fail "a frame other than the drives' heartbeats and estimates on the bus"
fi
"$BIN/roam" learn --csv "$OUT.demos.csv" --out "$OUT.model.json" > "$OUT.learn.out" 2>&1 \
  || fail "roam learn --csv refused the recording: $(cat "$OUT.learn.out")"
note "pass"
