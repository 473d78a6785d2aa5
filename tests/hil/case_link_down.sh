#!/usr/bin/env bash
# HIL: `ip link set vcan0 down` while streaming → the stream latches (the interface is down:
# bus-off) and exits 3 promptly: within the setpoint timeout (the latch; in fact at the next
# send), without waiting for a confirmation that cannot come through a down interface ("stop:
# NOT confirmed" at once), with room for the VM's stalls.
# PROTOCOL=cia402 (case_cia402_link_down.sh) runs the same on CiA 402 drives.
CASE=${CASE:-link_down}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
start_candump
start_two_drives "$PROTOCOL"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${AXES[@]}" --iface vcan0 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 15 > "$OUT.stream.out" 2>&1 &
RP=$!
PIDS+=($RP)
sleep "$FAULT_AFTER_S"
kill -0 "$RP" 2>/dev/null || { cat "$OUT.stream.out" >&2; fail "roam stream ended before the link went down"; }
t_down=$(date +%s.%N)
ip link set vcan0 down || fail "ip link set vcan0 down failed"
wait "$RP"
rc=$?
t_exit=$(date +%s.%N)
ip link set vcan0 up
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: .*bus-off" "$OUT.stream.out" || fail "no bus-off fault latched"
grep -q "^stop: NOT confirmed" "$OUT.stream.out" || fail "the summary does not say the stop is NOT confirmed"
grep -q "did not confirm the stop" "$OUT.stream.out" || fail "no error naming the unconfirmed stop"
# the latch within the 0.5 s setpoint timeout (STREAM_VM_OPTS; in fact at the next send), no
# wait for a confirmation, + 0.4 s for the VM's stalls and for starting ip
awk -v a="$t_down" -v b="$t_exit" 'BEGIN { d = b - a; printf "link down -> exit: %.3f s\n", d > "/dev/stderr"; exit !(d <= 0.9) }' \
  || fail "roam stream took longer than 0.9 s (the setpoint timeout + 0.4 s) to exit after the link went down"
note "pass"
