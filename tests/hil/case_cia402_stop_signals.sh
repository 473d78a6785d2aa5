#!/usr/bin/env bash
# HIL (CiA 402): SIGTERM, SIGINT and SIGHUP to `roam stream`, (a) while it streams and (b)
# during the SDO configuration, for both nodes (docs/can.md S9):
#  (a) after the signal: RPDO2 target 0, controlword 0x0007 then 0x0006, NMT pre-operational,
#      then the write 0x1016:01 = 0 (the heartbeat consumer off) and the drive's ack; no
#      non-zero target after the stop began; exit 0, idle confirmed and the consumers cleared.
#  (b) the simulated drives answer each SDO request 250 ms late (`drive-sim --sdo-delay-ms`),
#      so the 37 start-up writes take 9 s and the signal is sent after the drives have
#      seen their third request: no NMT start ever, no non-zero target, NMT pre-operational and
#      the 0x1016:01 = 0 write after the signal, exit 0 (a drive never started needs no
#      idle confirmation).
# After every run the master is gone for 0.6 s (twice the 300 ms consumer time): no drive
# raises the heartbeat-loss EMCY 0x8130. One simulator per part; each run has its own candump log.
CASE=cia402_stop_signals
. "$(dirname "$0")/case_lib.sh"
use_shm
# count PATTERN: lines of the simulator's stderr matching PATTERN
count() { grep -c "$1" "$OUT.sim.err"; }
# last_sdo N: the simulator's last "SDO requests: K" for node N (0 before any)
last_sdo() { grep "node $1: SDO requests: " "$OUT.sim.err" | tail -n 1 | awk '{print $NF + 0}' | grep . || echo 0; }
# stream_run TAG SIGNAL WHEN [stream options]: start a stream, wait for WHEN (streaming: both
# drives Operation enabled and 1 s of streaming; configuring: both drives have seen 3 more SDO
# requests), send SIGNAL; sets RC and T_SIG
stream_run() {
  local tag=$1 sig=$2 when=$3 n b
  shift 3
  candump -L -r 8388608 vcan0 > "$OUT.$tag.log" 2>/dev/null &
  local dump=$!
  PIDS+=($dump)
  sleep 0.2
  for n in 2 3; do
    if [ "$when" = streaming ]; then b[$n]=$(count "node $n: operation enabled"); else b[$n]=$(last_sdo $n); fi
  done
  "$BIN/roam" stream --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
    --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 30 --setpoint-timeout-ms 500 \
    "${CIA_VM_OPTS[@]}" "$@" > "$OUT.$tag.stream.out" 2>&1 &
  local stream=$!
  PIDS+=($stream)
  for n in 2 3; do
    if [ "$when" = streaming ]; then
      wait_for 20 eval '[ "$(count "node $n: operation enabled")" -gt "${b[$n]}" ]' || fail "$tag: node $n never reached Operation enabled"
    else
      wait_for 20 eval '[ "$(last_sdo $n)" -ge $((b[n] + 3)) ]' || fail "$tag: node $n: its SDO configuration did not start"
    fi
  done
  [ "$when" = streaming ] && sleep 1
  kill -0 $stream 2>/dev/null || fail "$tag: roam stream ended before the signal: $(head -n 1 "$OUT.$tag.stream.out")"
  T_SIG=$(date +%s.%N)
  kill -"$sig" $stream
  wait $stream
  RC=$?
  sleep 0.6   # the master is gone: a consumer left armed would fire after 300 ms
  kill $dump 2>/dev/null
  wait $dump 2>/dev/null
  note "$tag: exit $RC"
  cat "$OUT.$tag.stream.out" >&2
  [ "$RC" -eq 0 ] || fail "$tag: roam stream exited $RC, expected 0"
  grep -q "stopped: stop requested (signal)" "$OUT.$tag.stream.out" || fail "$tag: not stopped by the signal"
  grep -q "faults: none" "$OUT.$tag.stream.out" || fail "$tag: faults latched"
  grep -q "drives idle after stop: confirmed by heartbeat; heartbeat consumers 0x1016:01 cleared" "$OUT.$tag.stream.out" \
    || fail "$tag: idle or the consumer clear not confirmed"
  [ "$(count 'EMCY 0x8130')" -eq 0 ] || fail "$tag: a heartbeat-loss EMCY 0x8130 after the master left"
}
# on_wire TAG MOVED: the stop sequence for both nodes after T_SIG (see the header); MOVED 1: a
# non-zero target went out before the signal, 0: no NMT start and no non-zero target at all.
# The stop begins with the run of target-0 frames that leads into controlword 0x0007: T_SIG is
# taken before the kill, and a zero target between the two can be a cycle's hold on stale
# feedback (seen after a 55 ms VM stall), after which streaming resumes until the signal lands.
# How late the stop may come is bounded by the NMT pre-operational's 0.5 s after T_SIG.
on_wire() {
  local tag=$1 moved=$2 n
  for n in 2 3; do
    frames "$tag" | awk -v n=$n -v ts="$T_SIG" -v moved=$moved -v tag="$tag" \
      -v rpdo1="$(cob $n 0x200)" -v rpdo2="$(cob $n 0x300)" -v sdo_rx="$(cob $n 0x600)" -v sdo_tx="$(cob $n 0x580)" \
      -v preop="80$(printf '%02X' $n)" -v start="01$(printf '%02X' $n)" '
      $2 == rpdo2 && $3 != "0000000000000000" {
        if ($1 < ts) nonzero_before = 1
        else if (cw7) bad = "a non-zero target after the stop began"
        else run = 0
      }
      $2 == rpdo2 && $3 == "0000000000000000" && $1 >= ts && !run && !cw7 { run = $1 }
      $2 == "000" && $3 == start { started = 1 }
      $2 == sdo_rx && $1 < ts { configuring = 1 }
      $2 == rpdo1 && substr($3, 1, 4) == "0700" && $1 >= ts && run && !cw7 { cw7 = $1; zero = run }
      $2 == rpdo1 && substr($3, 1, 4) == "0600" && cw7 && !cw6 { cw6 = $1 }
      $2 == "000" && $3 == preop && $1 >= ts && cw6 && !pre { pre = $1 }
      $2 == sdo_rx && $3 == "2316100100000000" && pre && !clear { clear = $1 }
      $2 == sdo_tx && $3 == "6016100100000000" && clear && !ack { ack = $1 }
      END {
        if (moved && !nonzero_before) bad = "no non-zero target before the signal"
        if (!moved && nonzero_before) bad = "a non-zero target although never started"
        if (!moved && started) bad = "NMT start although stopped during the configuration"
        if (!moved && !configuring) bad = "no SDO configuration before the signal"
        if (bad == "") {
          if (!run) bad = "no target 0 after the signal"
          else if (!cw7) bad = "no controlword 0x0007 after the target 0"
          else if (!cw6) bad = "no controlword 0x0006 after 0x0007"
          else if (!pre) bad = "no NMT pre-operational after 0x0006"
          else if (pre - ts > 0.5) bad = sprintf("NMT pre-operational %.3f s after the signal", pre - ts)
          else if (!clear) bad = "no 0x1016:01 = 0 write after the NMT pre-operational"
          else if (!ack) bad = "the 0x1016:01 = 0 write not acknowledged"
        }
        if (bad != "") { print tag ": node " n ": " bad > "/dev/stderr"; exit 1 }
        printf "%s: node %d: signal -> target 0 %.3f s, NMT pre-op %.3f s, 0x1016:01 = 0 %.3f s\n", tag, n, zero - ts, pre - ts, clear - ts > "/dev/stderr"
      }' || fail "$tag: node $n: no clean stop on the wire"
  done
}
# (a) streaming
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=0.4 --start-turns 3=0.4
for sig in TERM INT HUP; do
  stream_run "stream_sig$sig" "$sig" streaming
  on_wire "stream_sig$sig" 1
done
stop_sim
cp "$OUT.sim.err" "$OUT.streaming.sim.err"
# (b) during the SDO configuration: 250 ms per reply, the master waits up to 1 s for each (in
# the VM the signal comes 1-2 s after the third request: seconds before the configuration ends)
start_sim --protocol cia402 --node 2 --node 3 --sdo-delay-ms 250
for sig in TERM INT HUP; do
  stream_run "config_sig$sig" "$sig" configuring --sdo-timeout-ms 1000 --arm-timeout-ms 60000
  on_wire "config_sig$sig" 0
done
stop_sim
note "pass"
