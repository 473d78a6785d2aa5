#!/usr/bin/env bash
# HIL: kinesthetic teaching over vcan. `roam drive-sim --play` moves two idle simulated drives
# along three demonstrations (a hand on an unpowered arm), `roam record` records them from the
# drives' own feedback, and `roam learn --csv` learns from the file. Asserted: exactly three
# demonstrations; each one's sample count within -20 % / +10 samples of its played duration ×
# 100 Hz; its start and end within 0.5 task units of the played ones; the recorder sent
# nothing that could move a drive (ODrive: no frame at all; CiA 402: no RPDO, the drives never
# in Operation enabled); the file is what roam learn reads.
# PROTOCOL=cia402 (case_cia402_record.sh) runs the same on CiA 402 drives (nodes 2, 3).
CASE=${CASE:-record}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
use_shm
# Three 2D minimum-jerk demonstrations to (0, 0) with a sideways bump, 100 Hz, in task units
# (0.01 turn each): from (-30, 10) in 2.0 s, (-20, -25) in 2.5 s, (10, -30) in 1.5 s.
awk 'BEGIN {
  print "demo,t,x,y"
  split("-30 -20 10", x0, " "); split("10 -25 -30", y0, " "); split("2.0 2.5 1.5", T, " "); split("5 -4 3", b, " ")
  for (k = 1; k <= 3; k++) {
    n = T[k] * 100
    for (i = 0; i <= n; i++) {
      u = i / n; s = u * u * u * (10 - 15 * u + 6 * u * u)
      px = x0[k] * (1 - s) - b[k] * sin(3.141592653589793 * s) * y0[k] / 40
      py = y0[k] * (1 - s) + b[k] * sin(3.141592653589793 * s) * x0[k] / 40
      printf "%d,%.2f,%.6f,%.6f\n", k, i / 100, px, py
    }
  }
}' > "$OUT.play.csv"
if [ "$PROTOCOL" = cia402 ]; then
  start_candump_big
  NODES=(--protocol cia402 --node 2 --node 3) AXES=(--protocol cia402 --axis x=2 --axis y=3)
  PLAY_AXES=(--play-axis x=2 --play-axis y=3)
else
  start_candump
  NODES=(--node 0 --node 1) AXES=(--axis x=0 --axis y=1)
  PLAY_AXES=(--play-axis x=0 --play-axis y=1)
fi
# The first demonstration starts 4 s after the simulator: time for the recorder to start (and
# configure CiA 402 drives) in the VM. The recorder's timeouts allow the VM's stalls (500 ms).
start_sim "${NODES[@]}" --play "$OUT.play.csv" "${PLAY_AXES[@]}" --play-turns-per-unit 0.01 \
  --play-start-delay-s 4 --play-pause-s 1.5
"$BIN/roam" record --iface vcan0 "${AXES[@]}" --turns-per-unit 0.01 --rate-hz 100 --start-speed 3 --rest-s 0.5 \
  --demos 3 --duration-s 40 --heartbeat-timeout-ms 500 --feedback-timeout-ms 500 --out "$OUT.demos.csv" \
  > "$OUT.record.out" 2>&1
rc=$?
sleep 0.3
stop_sim
cat "$OUT.record.out" >&2
[ $rc -eq 0 ] || fail "roam record exited $rc"
grep -q "roam record: stopped: --demos reached .* 3 demonstrations" "$OUT.record.out" || fail "not 3 demonstrations"
[ "$(grep -c '^demo [123]: ' "$OUT.record.out")" = 3 ] || fail "not 3 demonstrations printed"
# per demonstration: samples, start and end against the played file
check_recording "$OUT.play.csv" "$OUT.demos.csv" 3 0.5 || fail "recorded demonstrations do not match the played ones"
if [ "$PROTOCOL" = cia402 ]; then
  frames | awk '$2 == "202" || $2 == "203" || $2 == "302" || $2 == "303" { n++ } END { exit n > 0 }' \
    || fail "an RPDO went to a drive"
  ! grep -qi "operation enabled" "$OUT.sim.err" || fail "a drive reached Operation enabled"
  frames | awk '$2 == "080" { n++ } END { exit n < 500 }' || fail "fewer than 500 SYNCs"
else
  frames | awk '$2 != "001" && $2 != "009" && $2 != "021" && $2 != "029" { print; n++ } END { exit n > 0 }' \
    || fail "a frame other than the drives' heartbeats and estimates on the bus"
fi
"$BIN/roam" learn --csv "$OUT.demos.csv" --out "$OUT.model.json" > "$OUT.learn.out" 2>&1 \
  || fail "roam learn --csv refused the recording: $(cat "$OUT.learn.out")"
note "pass"
