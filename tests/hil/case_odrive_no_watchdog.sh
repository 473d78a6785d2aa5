#!/usr/bin/env bash
# HIL: simulated ODrives without their watchdog (the `roam drive-sim` default, as a real ODrive
# ships) → `roam stream` refuses them at arm time: exit 3, a message naming each node and what
# to set on the ODrive, and never a non-zero velocity on the bus — during the watchdog proof
# nothing at all goes to the axes (decoded from the candump log).
CASE=odrive_no_watchdog
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --node 0 --node 1 --start-turns 0=0.4 --start-turns 1=0.4
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 10 \
  > "$OUT.stream.out" 2> "$OUT.stream.err"
rc=$?
sleep 0.3
stop_sim
cat "$OUT.stream.out" "$OUT.stream.err" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (refused)"
grep -q "faults: .*watchdog-unproven" "$OUT.stream.out" || fail "no watchdog-unproven fault"
for n in 0 1; do
  grep -q "(node $n): drive watchdog NOT proven" "$OUT.stream.out" || fail "node $n: the summary does not say NOT proven"
  grep -q "error: axis [xy] (node $n): the drive-side watchdog did not trip.*axis.config.enable_watchdog = True and axis.config.watchdog_timeout" \
    "$OUT.stream.err" || fail "node $n: no message naming the node and the ODrive settings"
done
grep -q "warning: --no-drive-watchdog-check" "$OUT.stream.err" && fail "a warning about a check that was made"
# Refused after the proof's wait (200 ms + the 250 ms heartbeat timeout), not at once, not late.
awk '/^roam stream: stopped:/ { for (i = 1; i <= NF; i++) if ($i == "after") t = $(i + 1) } END { exit !(t > 0.4 && t < 3) }' \
  "$OUT.stream.out" || fail "refused after $(grep -o 'after [0-9.]* s' "$OUT.stream.out"), expected 0.45-3 s"
# The bus, both nodes (Set_Input_Vel 0x00D/0x02D, Set_Axis_State 0x007/0x027): every setpoint
# zero; between the proof's closed-loop request and the stop's IDLE only the stop's own zero
# (right before its IDLE); the axes never left their start.
frames | awk '$2=="00D" || $2=="02D" { n++; if ($3 != "0000000000000000") bad=1 } END { exit bad || n == 0 }' \
  || fail "a non-zero (or no) Set_Input_Vel on the bus: $(frames | awk '$2=="00D" || $2=="02D"' | sort -u -k3 | head -3)"
for p in 0 2; do
  frames | awk -v sv="0${p}D" -v st="0${p}7" '
    $2==st && $3=="08000000" && !cl { cl=1; next }
    $2==st && $3=="01000000" && cl { idle=1; exit }
    $2==sv && cl { between++ }
    END { exit !(cl && idle && between == 1) }' || fail "node $((p / 2)): a setpoint during the watchdog proof, or no closed-loop request / IDLE"
done
awk '/^node [01]:/ { n++; if ($3 != "IDLE" || $7 != 0.4) bad=1 } END { exit bad || n != 2 }' "$OUT.sim.out" \
  || fail "a drive not IDLE or moved: $(cat "$OUT.sim.out")"
note "pass"
