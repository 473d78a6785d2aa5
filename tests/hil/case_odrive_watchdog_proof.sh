#!/usr/bin/env bash
# HIL: simulated ODrives with their watchdog on (200 ms) → `roam stream` proves it on each axis
# before moving: closed loop at zero, nothing to the axis until its heartbeat reports
# WATCHDOG_TIMER_EXPIRED (0x800) and IDLE, then Clear_Errors, the arm sequence again (with
# Set_Limits carrying --max-vel-turns-per-s) and streaming; the summary gives the proof's cost.
CASE=odrive_watchdog_proof
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --node 0 --node 1 --start-turns 0=0.4 --start-turns 1=0.4 --watchdog-timeout-ms 200
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --drive-watchdog-ms 200 --duration-s 3 \
  > "$OUT.stream.out" 2> "$OUT.stream.err"
rc=$?
sleep 0.3
stop_sim
cat "$OUT.stream.out" "$OUT.stream.err" "$OUT.sim.err" >&2
[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: duration elapsed" "$OUT.stream.out" || fail "did not stream for the duration"
grep -q "faults: none" "$OUT.stream.out" || fail "faults latched"
for n in 0 1; do
  # the cost: at least the 200 ms of silence, at most that + the 250 ms margin (+ a cycle)
  awk -v n="$n" '$0 ~ "\\(node " n "\\): drive watchdog proven: tripped and reported after" {
      for (i = 1; i <= NF; i++) if ($i == "after") t = $(i + 1) }
    END { exit !(t > 200 && t < 460) }' "$OUT.stream.out" || fail "node $n: no proof in the summary, or its time is off"
  grep -q "node $n: WATCHDOG_TIMER_EXPIRED, IDLE" "$OUT.sim.err" || fail "node $n: the simulator's watchdog did not trip"
done
# 0.02 turn/s and 10 A as LE binary32: 0AD7A33C 00002041
for n in 0 1; do
  id() { printf '%03X' $((n * 32 + $1)); }  # node << 5 | command
  frames | awk -v n="$n" -v hb="$(id 1)" -v sv="$(id 13)" -v st="$(id 7)" -v ce="$(id 24)" -v sl="$(id 15)" '
    $2==sl { if ($3 != "0AD7A33C00002041") badlim=1; lim++ }
    step == 0 && $2==st && $3=="08000000" { step=1; next }          # the proof: closed loop
    step == 1 && $2==sv { early=1 }                                   # nothing to the axis ...
    step == 1 && $2==hb && $3 ~ /^0008000001/ { step=2; next }        # ... until the trip
    step == 2 && $2==ce { step=3; next }                              # Clear_Errors
    step == 3 && $2==st && $3=="08000000" { step=4; next }            # armed again
    step < 4 && $2==sv && $3 != "0000000000000000" { moved=1 }       # no motion before that
    step == 4 && $2==sv && $3 != "0000000000000000" { streamed++ }
    END { printf "node %d: steps %d, early setpoints %d, Set_Limits %d, moving setpoints %d\n", n, step, early, lim, streamed > "/dev/stderr";
          exit !(step == 4 && !early && !moved && lim >= 2 && !badlim && streamed > 100) }' \
    || fail "node $n: not proof (closed loop, silence, trip), Clear_Errors, closed loop, Set_Limits 0.02/10, streaming"
done
note "pass"
