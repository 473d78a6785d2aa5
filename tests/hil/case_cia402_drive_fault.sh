#!/usr/bin/env bash
# HIL (CiA 402): drive 2 faults mid-run (overcurrent: Fault state, EMCY 0x2310) → the stream
# latches drive-error (EMCY code reported), stops both drives, exits 3.
CASE=cia402_drive_fault
. "$(dirname "$0")/case_lib.sh"
use_shm
start_candump_big
start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=1 \
  --fault drive-fault --fault-node 2 --fault-error 0x2310 --fault-after-s "$FAULT_AFTER_S"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${CIA_VM_OPTS[@]}" --protocol cia402 --iface vcan0 --axis x=2 --axis y=3 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 10 > "$OUT.stream.out" 2>&1
rc=$?
sleep 0.2
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: drive-error" "$OUT.stream.out" || fail "no drive-error fault"
grep -q "^axis x (node 2): fault, .* error 0x2310;" "$OUT.stream.out" || fail "the EMCY code 0x2310 is not reported for node 2"
# on the bus: the EMCY (082#1023...), then the quick stop to node 2 and the stop of node 3
frames | awk '$2=="082" && $3 ~ /^1023/ {e=$1} e != "" && $2=="202" && $3=="020003" && !q {q=$1}
  e != "" && $2=="203" && ($3=="070003" || $3=="020003") {s=1}
  END { if (e == "" || !q) exit 2; printf "EMCY -> quick stop: %.3f s\n", q-e > "/dev/stderr"; exit !(s && q-e < 0.05) }' \
  || fail "no quick stop within 50 ms of the EMCY, or node 3 not stopped"
note "pass"
