#!/usr/bin/env bash
# HIL: teach and repeat on an arm, end to end over vcan — the README's "Teach and repeat on an
# arm" section as a test.
#  1. teach: `roam drive-sim --robot --play` moves the idle simulated joints so that the tool
#     follows four demonstrations (a hand moving the arm); `roam record --robot` records them
#     from the drives' own encoder feedback (forward kinematics);
#  2. learn: `roam learn --csv` learns the recording; its rollouts from every recorded start
#     converge (within 1 cm of the attractor);
#  3. repeat: `roam stream --robot --model --obstacles` drives the simulated arm from a new start
#     to the attractor with an obstacle placed on the learned path from there (half-way along its
#     rollout: it is in the way).
# Asserted: four demonstrations, each with its played duration × 100 Hz samples (−20 % / +5 % + 10:
# the recorder keeps a pre-roll window before the motion and a little of the rest after it);
# the rollouts converge; the stream reaches the goal; and from the drives' own reported
# positions (roam-hil-check-arm, FK and link geometry independent of the streamer): the tool
# reaches the attractor, never enters the obstacle, no link enters it, no joint leaves its
# limits.
# ARM=planar3 (default): the planar 3-link arm and LASA Angle demonstrations 1-4 scaled into its
# workspace (8 mm per LASA unit); ARM=ur5 (case_teach_repeat_ur5.sh): the UR5 in 3D with four
# synthetic 3D demonstrations. PROTOCOL=cia402 (case_cia402_teach_repeat*.sh): CiA 402 drives.
CASE=${CASE:-teach_repeat}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
use_shm
if [ "${ARM:-planar3}" = ur5 ]; then
  ROBOT=$SRC/examples/robots/ur5.json
  DIM=3
  "$BIN/roam-make-arm-demos" --synthetic3d --offset -0.3,-0.45,0.2 --scale 0.2 --duration-s 2.5 --rate-hz 100 \
    --out "$OUT.play.csv" || fail "no demonstrations to play"
  # The elbow-up pose the hand starts from (inverse kinematics follows from there).
  SIM_START=(--start-turns 2=-19.28958 --start-turns 3=24.11197 --start-turns 4=-30.05959 --start-turns 5=-25.23720)
  IK_FROM=0,-1.2,1.5,-1.87,-1.57,0
  NEW_START=-0.5,-0.35,0.3
  SPEED=(--max-vel-turns-per-s 20 --max-accel-turns-per-s2 200)
  SIM_SPEED=(--vel-limit-turns-per-s 40 --accel-limit-turns-per-s2 400)
  RADIUS=0.04
  # Six drives: 200 Hz (six CiA 402 drives at 500 Hz exceed a 1 Mbit/s bus).
  RATE_HZ=$((RATE_HZ * 2 / 5))
else
  ROBOT=$SRC/examples/robots/planar_3link.json
  DIM=2
  [ -f "$LASA/Angle.mat" ] || fail "LASA dataset not found at $LASA (set ROAM_LASA_DIR)"
  "$BIN/roam-make-arm-demos" --lasa "$LASA/Angle.mat" --demos 1,2,3,4 --scale 0.008 --offset 0.45,0.3 \
    --duration-s 3 --rate-hz 100 --out "$OUT.play.csv" || fail "no demonstrations to play"
  # The pose the hand starts from: q = (0.5, 1, 1) rad, elbow bent (1.5915 turns per rad).
  SIM_START=(--start-turns 1=0.79577 --start-turns 2=1.59155 --start-turns 3=1.59155)
  IK_FROM=0.5,1,1
  NEW_START=0.12,0.35
  SPEED=()
  SIM_SPEED=()
  RADIUS=0.025
fi
if [ "$PROTOCOL" = cia402 ]; then
  start_candump_big
  SIM_OPTS=(--protocol cia402) REC=(--protocol cia402 --master-node 100)
  STREAM_ARM_OPTS=("${ARM_CIA402_TIMEOUTS[@]}")  # as start_arm's (case_lib.sh)
  SIM_SPEED=()  # a CiA 402 drive's limits come from the master (0x607F, 0x6083)
else
  start_candump
  SIM_OPTS=(--watchdog-timeout-ms 200) REC=() STREAM_ARM_OPTS=()
fi

# ---- 1. teach ----
# The hand rests half of --play-pause-s at each end (0.8 s): longer than the recorder's --rest-s
# (0.5 s) and its 0.1 s speed window, also when the VM runs late, so each demonstration ends
# before the hand lifts the arm to the next start.
start_sim "${SIM_OPTS[@]}" --robot "$ROBOT" "${SIM_START[@]}" --play "$OUT.play.csv" --play-start-delay-s "$PLAY_DELAY_S" --play-pause-s 1.6
"$BIN/roam" record --iface vcan0 "${REC[@]}" --robot "$ROBOT" --rate-hz 100 --rest-s 0.5 --demos 4 --duration-s 60 \
  --heartbeat-timeout-ms 600 --feedback-timeout-ms 600 --out "$OUT.demos.csv" > "$OUT.record.out" 2>&1
rc=$?
stop_sim
cat "$OUT.record.out" >&2
[ $rc -eq 0 ] || fail "roam record exited $rc"
grep -q "roam record: stopped: --demos reached .* 4 demonstrations" "$OUT.record.out" || fail "not 4 demonstrations"
! grep -q "end stop\|cannot reach" "$OUT.sim.err" || fail "the played path hit an end stop or was out of reach"
awk -F, 'FNR == 1 { next }
  FILENAME == ARGV[1] { k = $1; if (!(k in pt0)) pt0[k] = $2; pt1[k] = $2; next }
  { n[$1]++ }
  END {
    for (k = 1; k <= 4; k++) {
      want = (pt1[k] - pt0[k]) * 100
      printf "demo %d: %d samples (played %.0f)\n", k, n[k], want > "/dev/stderr"
      if (n[k] < 0.8 * want || n[k] > 1.05 * want + 10) bad = 1
    }
    exit bad
  }' "$OUT.play.csv" "$OUT.demos.csv" || fail "the recorded sample counts do not match the played durations"

# ---- 2. learn ----
"$BIN/roam" learn --csv "$OUT.demos.csv" --out "$OUT.model.json" > "$OUT.learn.out" 2>&1 \
  || fail "roam learn --csv refused the recording: $(cat "$OUT.learn.out")"
ATTRACTOR=$(sed -n 's/.*; attractor (\([^)]*\)); wrote .*/\1/p' "$OUT.learn.out" | tr -d ' ')
[ -n "$ATTRACTOR" ] || fail "no attractor in the model file"
STARTS=$(awk -F, -v d=$DIM 'NR > 1 && !($1 in s) { s[$1] = 1; printf "%s,%s%s ", $3, $4, (d == 3 ? "," $5 : "") }' "$OUT.demos.csv")
for start in $STARTS $NEW_START; do
  "$BIN/roam" rollout --model "$OUT.model.json" --from "$start" --dt 0.01 --steps 3000 --out "$OUT.rollout.csv" \
    > /dev/null 2>&1 || fail "roam rollout from $start failed"
  awk -F, -v a="$ATTRACTOR" -v d=$DIM -v s="$start" 'BEGIN { split(a, g, ",") } NR > 1 { last = $0 }
    END { split(last, v, ","); e = 0; for (i = 1; i <= d; i++) e += (v[i + 1] - g[i]) ^ 2
          printf "rollout from %s ends %.4f m from the attractor\n", s, sqrt(e) > "/dev/stderr"; exit sqrt(e) > 0.01 }' \
    "$OUT.rollout.csv" || fail "the learned model's rollout from $start does not converge"
done

# ---- 3. repeat, with an obstacle on the learned path ----
# The obstacle: half-way along the rollout from the new start, pushed out from the base (in the
# x-y plane) by 0.6 of its radius — the free path still enters it, and the tool goes round it
# on the base's side, where the links are (past it, the forearm would sweep through it: the
# arm_link_collision case tests that stop).
"$BIN/roam" rollout --model "$OUT.model.json" --from "$NEW_START" --dt 0.01 --steps 3000 --out "$OUT.free.csv" \
  > /dev/null 2>&1 || fail "roam rollout failed"
awk -F, -v d=$DIM -v r=$RADIUS 'NR > 1 { n++; for (i = 1; i <= d; i++) p[n, i] = $(i + 1)
    if (n > 1) { s = 0; for (i = 1; i <= d; i++) s += (p[n, i] - p[n - 1, i]) ^ 2; L[n] = L[n - 1] + sqrt(s) } }
  END { for (k = 2; k <= n && L[k] < L[n] / 2; k++); h = sqrt(p[k, 1] ^ 2 + p[k, 2] ^ 2)
        c = p[k, 1] + 0.6 * r * p[k, 1] / h; ax = r
        for (i = 2; i <= d; i++) { c = c ", " (p[k, i] + (i == 2 ? 0.6 * r * p[k, 2] / h : 0)); ax = ax ", " r }
        printf "{\"dimension\": %d, \"dynamics\": {\"type\": \"linear\", \"attractor\": [%s]},\n", d, c
        printf " \"obstacles\": [{\"shape\": \"ellipse\", \"center\": [%s], \"semi_axes\": [%s]}]}\n", c, ax }' \
  "$OUT.free.csv" > "$OUT.obstacle.json"
cat "$OUT.obstacle.json" >&2
# The drives start where the new start's inverse kinematics puts them (roam robot --ik).
START_TURNS=$("$BIN/roam" robot "$ROBOT" --ik "$NEW_START" --q "$IK_FROM" --print-start-turns) \
  || fail "no joint positions for the new start"
read -r -a NEW_TURNS <<< "$START_TURNS"
start_sim "${SIM_OPTS[@]}" --robot "$ROBOT" "${NEW_TURNS[@]}" "${SIM_SPEED[@]}"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${REC[@]}" "${STREAM_ARM_OPTS[@]}" "${ARM_HEARTBEAT_OPTS[@]}" --iface vcan0 --robot "$ROBOT" --model "$OUT.model.json" \
  --obstacles "$OUT.obstacle.json" "${SPEED[@]}" --rate-hz "$RATE_HZ" --tolerance 0.01 --duration-s 40 \
  --log "$OUT.run.csv" > "$OUT.stream.out" 2>&1
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: goal reached" "$OUT.stream.out" || fail "the attractor was not reached"
"$BIN/roam-hil-check-arm" "$ROBOT" "$OUT.run.csv" --scene "$OUT.obstacle.json" --attractor "$ATTRACTOR" \
  --tolerance 0.02 >&2 || fail "the arm broke a limit, entered the obstacle or missed the attractor"
note "pass"
