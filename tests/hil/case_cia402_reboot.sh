#!/usr/bin/env bash
# HIL (CiA 402): drive 3 reboots mid-run (boot-up message 0x703#00, its configuration gone) →
# the stream treats it as a fault: unexpected-state latched, quick stop to node 3 within 50 ms,
# node 2 stopped (0x07, 0x06, NMT pre-op), exit 3.
CASE=cia402_reboot
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=1 \
  --fault reboot --fault-node 3 --fault-after-s "$FAULT_AFTER_S"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 10 > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.3
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: unexpected-state" "$OUT.stream.out" || fail "no unexpected-state fault"
grep -q "boot-ups 1" "$OUT.stream.out" || fail "the boot-up was not counted"
grep -q "operation enabled" "$OUT.sim.err" || fail "the drives never ran before the reboot"
# on the bus: the mid-run boot-up (the last 703#00), then the quick stop to node 3
frames | awk '$2=="703" && $3=="00" {b=$1}
  b != "" && $2=="203" && $3=="020003" && !t2 {t2=$1}
  END { if (b == "" || !t2) exit 2; d=t2-b; printf "boot-up -> quick stop: %.3f s\n", d > "/dev/stderr"; exit (d < 0 || d > 0.05) }' \
  || fail "no quick stop within 50 ms of the boot-up message"
frames | awk '$2=="703" && $3=="00" {b=$1} b != "" && $2=="202" && $3=="070003" {f=1} END {exit !f}' || fail "node 2 was not stopped (0x07)"
note "pass"
