#!/usr/bin/env bash
# HIL: `ip link set vcan0 down` while streaming → the stream latches (the interface is down:
# bus-off) and stops promptly: its summary within the setpoint timeout (the latch; in fact at the
# next send), without waiting for a confirmation that cannot come through a down interface ("stop:
# NOT confirmed" at once), with room for the VM's stalls; then it exits 3.
# The times run from the moment `ip` has returned (the link is down by then; ip itself takes
# 0.1-0.3 s to start in the VM, which is not the streamer's; the summary may even come before ip
# has finished exiting: a negative time). The exit comes within the same bound, plus EXIT_S
# (case_lib.sh: the sanitized binary's leak check at exit).
# PROTOCOL=cia402 (case_cia402_link_down.sh) runs the same on CiA 402 drives.
CASE=${CASE:-link_down}
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=${PROTOCOL:-odrive}
export LC_NUMERIC=C  # $EPOCHREALTIME with a decimal point
start_candump
start_two_drives "$PROTOCOL"
# Its output through a FIFO: the reader notes when the first line comes (the summary: stdout is
# flushed only there, and nothing is written to stderr before it), without polling, whose forks
# take 0.1-0.3 s each in the VM on a loaded machine. (In /dev/shm: 9p shares have no FIFOs.)
FIFO_DIR=$(mktemp -d /dev/shm/roam-hil.XXXXXX) || fail "mktemp -d /dev/shm failed"
FIFO=$FIFO_DIR/stream.out
mkfifo "$FIFO" || fail "mkfifo $FIFO failed"
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${AXES[@]}" --iface vcan0 --scene "$SRC/examples/scenes/ellipse_2d.json" \
  --rate-hz "$RATE_HZ" --turns-per-unit 0.01 --max-vel-turns-per-s 0.02 --duration-s 15 > "$FIFO" 2>&1 &
RP=$!
PIDS+=($RP)
{ IFS= read -r line && echo "$EPOCHREALTIME" > "$OUT.t_summary" && printf '%s\n' "$line" && cat; } < "$FIFO" > "$OUT.stream.out" &
READER=$!
PIDS+=($READER)
sleep "$FAULT_AFTER_S"
kill -0 "$RP" 2>/dev/null || { cat "$OUT.stream.out" >&2; fail "roam stream ended before the link went down"; }
t_ip=$EPOCHREALTIME
ip link set vcan0 down || fail "ip link set vcan0 down failed"
t_down=$EPOCHREALTIME
wait "$RP"
rc=$?
t_exit=$EPOCHREALTIME
wait "$READER"
t_summary=$(cat "$OUT.t_summary" 2>/dev/null) || t_summary=$t_exit
rm -rf "$FIFO_DIR"
ip link set vcan0 up
stop_sim
cat "$OUT.stream.out" >&2
[ $rc -eq 3 ] || fail "roam stream exited $rc, expected 3 (latched fault)"
grep -q "faults: .*bus-off" "$OUT.stream.out" || fail "no bus-off fault latched"
grep -q "^stop: NOT confirmed" "$OUT.stream.out" || fail "the summary does not say the stop is NOT confirmed"
grep -q "did not confirm the stop" "$OUT.stream.out" || fail "no error naming the unconfirmed stop"
# the latch within the 0.5 s setpoint timeout (STREAM_VM_OPTS; in fact at the next send), no
# wait for a confirmation, + 0.4 s for the VM's stalls
awk -v i="$t_ip" -v a="$t_down" -v b="$t_summary" -v c="$t_exit" -v e="$EXIT_S" 'BEGIN {
      printf "link down -> summary: %.3f s, -> exit: %.3f s (ip took %.3f s)\n", b - a, c - a, a - i > "/dev/stderr"
      exit !(b - a <= 0.9 && c - a <= 0.9 + e) }' \
  || fail "roam stream took longer than 0.9 s (the setpoint timeout + 0.4 s) to stop, or 0.9 + $EXIT_S s to exit, after the link went down"
note "pass"
