#!/usr/bin/env bash
# HIL: the transport refuses every send for 1 s (a pfifo qdisc of length 0 on vcan0: write()
# fails with ENOBUFS, as a full queue on a real interface; checked in the VM's kernel) →
# tx-failure latches (--tx-failure-limit refused sends in a row, 64 by default: 2 drives, 32
# cycles, well before the 250 ms heartbeat timeout) and `roam stream` exits 3, the stop NOT
# confirmed: it cannot go out while every send is refused, and the simulated drives share the
# interface, so their answers cannot come back either. The ODrives stop by their own watchdog
# meanwhile (fed by nothing now). Also the send buffer (S12): the
# summary shows room for twice the worst burst, and with net.core.wmem_max too small for it
# `roam stream` refuses to start (exit 2) instead of running on a smaller buffer.
# PROTOCOL=cia402 (case_cia402_tx_refusal.sh) runs the same on CiA 402 drives.
CASE=${CASE:-tx_refusal}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
start_candump
start_two_drives "$PROTOCOL"
if [ "$PROTOCOL" = cia402 ]; then VEL_IDS='$2=="302" || $2=="303"'; else VEL_IDS='$2=="00D" || $2=="02D"'; fi
STREAM=("$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${AXES[@]}" --iface vcan0 --scene "$SRC/examples/scenes/ellipse_2d.json"
        --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02)
"${STREAM[@]}" --duration-s 15 > "$OUT.stream.out" 2>&1 &
RP=$!
PIDS+=($RP)
sleep "$FAULT_AFTER_S"
kill -0 "$RP" 2>/dev/null || { cat "$OUT.stream.out" >&2; fail "roam stream ended before the sends were refused"; }
frames | awk "($VEL_IDS) && \$3 !~ /^0+\$/ {n++} END {exit !(n > 0)}" || fail "no non-zero setpoint before the refusal"
t_refuse=$(date +%s.%N)
tc qdisc add dev vcan0 root pfifo limit 0 || fail "tc qdisc add failed"
t_refused=$(date +%s.%N)  # from here on every send is refused (tc itself takes 0.1-0.3 s in the VM)
# its summary (printed at exit) while the sends are still refused: the latch does not wait
wait_for 3 grep -q "^stop: " "$OUT.stream.out"
t_summary=$(date +%s.%N)
sleep "$(awk -v a="$t_refused" -v b="$t_summary" 'BEGIN { d = 1 - (b - a); print (d > 0 ? d : 0) }')"
tc qdisc del dev vcan0 root || fail "tc qdisc del failed"
wait "$RP"
rc=$?
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: tx-failure" "$OUT.stream.out" || fail "tx-failure was not the (first) fault latched"
grep -q "^stop: NOT confirmed" "$OUT.stream.out" || fail "the summary does not say the stop is NOT confirmed"
grep -q "did not confirm the stop" "$OUT.stream.out" || fail "no error naming the unconfirmed stop"
if [ "$PROTOCOL" != cia402 ]; then  # the last line of defence did its job: the drives' watchdog
  for n in 0 1; do
    grep -q "node $n: WATCHDOG_TIMER_EXPIRED, IDLE" "$OUT.sim.err" || fail "node $n: its watchdog did not trip"
  done
fi
# the refusals were the socket's: ENOBUFS from write(), at least the limit's 64
awk '/^bus vcan0: / { for (i = 1; i <= NF; i++) if ($i == "(ENOBUFS/EAGAIN") n = $(i + 1) + 0 } END { exit !(n >= 64) }' \
  "$OUT.stream.out" || fail "fewer than 64 sends refused with ENOBUFS"
# the latch within the 0.5 s setpoint timeout (the later of the two criteria; the count takes
# 64 ms) + 1 s waiting for the confirmation that cannot come + 0.4 s for the VM's stalls and
# for starting tc
awk -v a="$t_refused" -v b="$t_summary" -v c="$t_refuse" 'BEGIN { d = b - a; printf "refusal -> summary: %.3f s (tc took %.3f s)\n", d, a - c > "/dev/stderr"; exit !(d <= 1.9) }' \
  || fail "roam stream took longer than 1.9 s to stop after the sends were refused"
frames | awk -v t="$t_refused" "\$1 > t && ($VEL_IDS) && \$3 !~ /^0+\$/ {bad=1} END {exit bad}" \
  || fail "a non-zero setpoint reached the bus after the sends were refused"

# The send buffer: room for twice the worst burst of one cycle.
awk '/^bus errors: / { for (i = 1; i <= NF; i++) { if ($i == "buffer") n = $(i + 1) + 0; if ($i == "burst") b = $(i + 1) + 0 } }
     END { printf "send buffer %d frames, worst burst %d\n", n, b > "/dev/stderr"; exit !(b > 0 && n >= 2 * b) }' \
  "$OUT.stream.out" || fail "the send buffer does not hold twice the worst burst"
# A kernel that will not grant it: refused before anything is sent (exit 2, naming the setting).
wmem=$(cat /proc/sys/net/core/wmem_max)
echo 8192 > /proc/sys/net/core/wmem_max || fail "cannot lower net.core.wmem_max"
"${STREAM[@]}" --duration-s 1 > "$OUT.small.out" 2>&1
rc=$?
echo "$wmem" > /proc/sys/net/core/wmem_max
cat "$OUT.small.out" >&2
[ $rc -eq 2 ] || fail "with net.core.wmem_max 8192 roam stream exited $rc, expected 2"
grep -q "raise net.core.wmem_max" "$OUT.small.out" || fail "the error does not name net.core.wmem_max"
note "pass"
