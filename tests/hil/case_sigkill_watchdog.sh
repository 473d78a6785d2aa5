#!/usr/bin/env bash
# HIL: the streamer killed with SIGKILL (no clean shutdown possible) → the simulated drives'
# watchdog expires (200 ms) and idles them: WATCHDOG_TIMER_EXPIRED (0x800) in their heartbeats.
# (The streamer's watchdog proof at arm time trips it once before: the checks look after the
# last command.)
CASE=sigkill_watchdog
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump
start_sim --node 0 --node 1 --start-turns 0=0.4 --start-turns 1=0.4 --watchdog-timeout-ms 200
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 30 > "$OUT.stream.out" 2>&1 &
STREAM=$!
wait_for 15 grep -q CLOSED_LOOP_CONTROL "$OUT.sim.err" || fail "the drives never entered closed loop"
sleep 1   # streaming
kill -KILL $STREAM
wait $STREAM 2>/dev/null
sleep 0.6
stop_sim
cat "$OUT.sim.err" >&2
for n in 0 1; do
  [ "$(grep -c "node $n: WATCHDOG_TIMER_EXPIRED, IDLE" "$OUT.sim.err")" -ge 2 ] || fail "node $n: no watchdog expiry (proof + kill)"
done
# on the bus: heartbeats with error 0x800 and state IDLE from both nodes, after the last command
frames | awk '$2=="00D" || $2=="02D" {a=0; b=0} $2=="001" && $3 ~ /^0008000001/ {a=1} $2=="021" && $3 ~ /^0008000001/ {b=1} END {exit !(a && b)}' \
  || fail "no WATCHDOG_TIMER_EXPIRED heartbeat on the bus"
frames | awk '$2=="00D" {last=$1; t=0} $2=="001" && $3 ~ /^0008000001/ && !t {t=$1} END {d=t-last; printf "last command -> watchdog heartbeat: %.3f s\n", d > "/dev/stderr"; exit !(d > 0.2 && d < 0.2 + 0.1 + 0.05)}' \
  || fail "the watchdog heartbeat did not follow the last command by 200-350 ms"
note "pass"
