#!/usr/bin/env bash
# HIL: SIGTERM, SIGINT and SIGHUP to `roam stream` (ODrive) while it streams → the clean stop
# on the wire, for both nodes: Set_Input_Vel 0 after the signal and then Set_Axis_State IDLE,
# no non-zero setpoint after the IDLE request, the drives' heartbeats saying IDLE, and exit 0
# with "drives idle after stop: confirmed by heartbeat" (docs/can.md S9). Then the drives stop
# answering (the simulator frozen with SIGSTOP) just before a SIGTERM: the stop is still sent,
# but nothing confirms it, and that is exit 3 ("NOT confirmed"), not 0. One simulator serves
# every run (each stream arms the drives again); each run has its own candump log.
CASE=stop_signals
. "$(dirname "$0")/case_lib.sh"
use_shm
start_sim --node 0 --node 1 --start-turns 0=0.4 --start-turns 1=0.4 --watchdog-timeout-ms 200
# stream_run TAG SIGNAL [stream options]: a stream until the drives are in closed loop and it has
# streamed for 1 s, then SIGNAL; sets RC (its exit status) and T_SIG (when the signal was sent)
stream_run() {
  local tag=$1 sig=$2 n before
  shift 2
  candump -L -r 8388608 vcan0 > "$OUT.$tag.log" 2>/dev/null &
  local dump=$!
  PIDS+=($dump)
  sleep 0.2
  for n in 0 1; do before[$n]=$(grep -c "node $n: .*CLOSED_LOOP_CONTROL" "$OUT.sim.err"); done
  "$BIN/roam" stream "${STREAM_VM_OPTS[@]}" --iface vcan0 --axis x=0 --axis y=1 --scene "$SRC/examples/scenes/ellipse_2d.json" \
    --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 30 "$@" > "$OUT.$tag.stream.out" 2>&1 &
  local stream=$!
  PIDS+=($stream)
  # Twice into closed loop: the watchdog proof's (then IDLE by the drive's watchdog), and the arm's.
  for n in 0 1; do
    wait_for 15 eval '[ "$(grep -c "node $n: .*CLOSED_LOOP_CONTROL" "$OUT.sim.err")" -gt "$((before[$n] + 1))" ]' \
      || fail "$tag: node $n never entered closed loop after its watchdog proof"
  done
  sleep 1   # streaming
  kill -0 $stream 2>/dev/null || fail "$tag: roam stream ended before the signal: $(head -n 1 "$OUT.$tag.stream.out")"
  [ -n "${FREEZE:-}" ] && kill -STOP "$SIM"
  T_SIG=$(date +%s.%N)
  kill -"$sig" $stream
  wait $stream
  RC=$?
  [ -n "${FREEZE:-}" ] && kill -CONT "$SIM"
  sleep 0.3
  kill $dump 2>/dev/null
  wait $dump 2>/dev/null
  note "$tag: exit $RC"
  cat "$OUT.$tag.stream.out" >&2
}
# stop_on_wire TAG: for both nodes, non-zero setpoints before the signal; after it the zero
# setpoint, then the IDLE request within 0.5 s, and no non-zero setpoint after the IDLE request
stop_on_wire() {
  local tag=$1 n vel state
  for n in 0 1; do
    vel=$(printf '%03X' $((n * 32 + 0x0D)))
    state=$(printf '%03X' $((n * 32 + 0x07)))
    frames "$tag" | awk -v vel="$vel" -v st="$state" -v ts="$T_SIG" -v tag="$tag" -v n=$n '
      function zero(d) { return substr(d, 1, 8) == "00000000" || substr(d, 1, 8) == "00000080" }
      $2 == vel && !zero($3) { if (idle) bad = "a non-zero setpoint after the IDLE request"; if ($1 < ts) moving = 1 }
      $2 == vel && zero($3) && $1 >= ts && !idle { z = $1 }
      $2 == st && $3 == "01000000" && $1 >= ts && !idle { idle = $1 }
      END {
        if (!moving) bad = "no non-zero setpoint before the signal"
        else if (!z) bad = "no zero setpoint after the signal before the IDLE request"
        else if (!idle) bad = "no IDLE request after the signal"
        else if (idle - ts > 0.5) bad = sprintf("the IDLE request came %.3f s after the signal", idle - ts)
        if (bad != "") { print tag ": node " n ": " bad > "/dev/stderr"; exit 1 }
        printf "%s: node %d: signal -> zero %.3f s, -> IDLE request %.3f s\n", tag, n, z - ts, idle - ts > "/dev/stderr"
      }' || fail "$tag: node $n: no clean stop on the wire"
  done
}
for sig in TERM INT HUP; do
  stream_run "sig$sig" "$sig"
  [ "$RC" -eq 0 ] || fail "SIG$sig: roam stream exited $RC, expected 0"
  grep -q "stopped: stop requested (signal)" "$OUT.sig$sig.stream.out" || fail "SIG$sig: not stopped by the signal"
  grep -q "faults: none" "$OUT.sig$sig.stream.out" || fail "SIG$sig: faults latched"
  grep -q "drives idle after stop: confirmed by heartbeat" "$OUT.sig$sig.stream.out" || fail "SIG$sig: idle not confirmed"
  stop_on_wire "sig$sig"
  # the drives' own word: a heartbeat (0x001 / 0x021) with no error and state IDLE after the signal
  for n in 0 1; do
    hb=$(printf '%03X' $((n * 32 + 0x01)))
    frames "sig$sig" | awk -v id="$hb" -v ts="$T_SIG" '$2 == id && $1 > ts && $3 ~ /^0000000001/ {f = 1} END {exit !f}' \
      || fail "SIG$sig: node $n: no IDLE heartbeat after the stop"
  done
done
# Unconfirmed: the drives frozen, the host's own timeouts long enough (1.5 s) that nothing latches
# before the signal is seen; the settle wait (2 × 1.5 s) sees no heartbeat.
FREEZE=1 stream_run frozen TERM --heartbeat-timeout-ms 1500 --feedback-timeout-ms 1500
[ "$RC" -eq 3 ] || fail "frozen drives: roam stream exited $RC, expected 3 (idle NOT confirmed)"
grep -q "faults: none" "$OUT.frozen.stream.out" || fail "frozen drives: a fault latched (the test wants the unconfirmed stop alone)"
grep -q "drives idle after stop: NOT confirmed" "$OUT.frozen.stream.out" || fail "frozen drives: no \"NOT confirmed\""
stop_on_wire frozen
stop_sim
note "pass"
