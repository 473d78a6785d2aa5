#!/usr/bin/env bash
# HIL (CiA 402): the master (roam stream) killed with SIGKILL → the simulated drives' master
# heartbeat consumer (0x1016, 300 ms) expires: EMCY 0x8130 from both drives and the 0x6007
# reaction (quick stop): the statusword leaves Operation enabled. The RPDO2 event timer is
# switched off (--rpdo-timeout-ms 0) so the heartbeat consumer alone is what stops them (and the
# host watchdog relaxed to 500 ms: on a loaded host the VM stalls > 100 ms now and then). After
# the kill this script produces two SYNCs (cansend) so the drives' TPDO1 shows the statusword.
CASE=cia402_sigkill
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=0.4 --start-turns 3=0.4
"$BIN/roam" stream --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 30 --rpdo-timeout-ms 0 --setpoint-timeout-ms 500 \
  > "$OUT.stream.out" 2>&1 &
STREAM=$!
PIDS+=($STREAM)
for n in 2 3; do
  wait_for 15 grep -q "node $n: operation enabled" "$OUT.sim.err" || fail "node $n never reached Operation enabled"
done
sleep 1   # streaming
kill -0 $STREAM 2>/dev/null || fail "roam stream ended before the kill: $(head -n 1 "$OUT.stream.out")"
kill -KILL $STREAM
wait $STREAM 2>/dev/null
sleep 0.6
cansend vcan0 080#
sleep 0.05
cansend vcan0 080#
sleep 0.1
stop_sim
cat "$OUT.sim.err" >&2
for n in 2 3; do
  grep -q "node $n: EMCY 0x8130, quick stop active\|node $n: EMCY 0x8130, switch on disabled" "$OUT.sim.err" \
    || fail "node $n: no heartbeat-consumer EMCY with a quick stop"
  # on the bus: EMCY 0x8130 (error register 0x11) from the node after the master's last heartbeat
  emcy=$(cob $n 0x080)
  frames | awk '$2=="701" {last=$1} $2==id && $3 ~ /^308111/ && !t {t=$1}
    END { if (!t || last == "") exit 2; d=t-last; printf "node %d: last master heartbeat -> EMCY 0x8130: %.3f s\n", n, d > "/dev/stderr"; exit !(d > 0.25 && d < 0.45) }' \
    id="$emcy" n=$n || fail "node $n: EMCY 0x8130 not 250-450 ms (the 300 ms consumer time, bus-measured) after the master's last heartbeat"
  # the statusword: Operation enabled while streaming, not any more after the kill
  statuswords $n > "$OUT.sw$n"
  awk '$3 == 1 {f=1} END {exit !f}' "$OUT.sw$n" || fail "node $n: TPDO1 never showed Operation enabled"
  last=$(tail -n 1 "$OUT.sw$n")
  note "node $n: last TPDO1 statusword: $last"
  [ "$(echo "$last" | awk '{print $3}')" = 0 ] || fail "node $n: still Operation enabled after the master died ($last)"
done
note "pass"
