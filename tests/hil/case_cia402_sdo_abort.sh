#!/usr/bin/env bash
# HIL (CiA 402): drive 3 aborts the SDO write of 0x6060:00 (modes of operation) during the
# start-up configuration with 0x06090030 → roam stream fails with a clear message naming the
# object and the abort code, exits non-zero, and never commands motion.
CASE=cia402_sdo_abort
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --fault sdo-abort --fault-node 3 --fault-object 0x6060:0 \
  --fault-abort-code 0x06090030
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 5 > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.2
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -ne 0 ] || fail "roam stream exited 0 despite the SDO abort"
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "axis y (node 3): configuration failed: SDO abort on object 0x6060:00" "$OUT.stream.out" \
  || fail "no error naming the object 0x6060:00"
grep -q "abort code 0x06090030 (invalid value for parameter)" "$OUT.stream.out" || fail "no error naming the abort code"
grep -q "faults: drive-error" "$OUT.stream.out" || fail "no drive-error fault"
# on the bus: the abort from node 3 (583#80 6060 00 30000906), and never a non-zero target
frames | awk '$2=="583" && $3=="8060600030000906" {f=1} END {exit !f}' || fail "no SDO abort frame on the bus"
frames | awk '($2=="302" || $2=="303") && $3!="0000000000000000" {bad=1} END {exit bad}' || fail "a non-zero target was sent"
note "pass"
