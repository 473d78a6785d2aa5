#!/usr/bin/env bash
# soak_run.sh BIN_DIR ARTIFACT_DIR SOURCE_DIR PROTOCOL SECONDS — the soak, inside
# scripts/vcan-run.sh (scripts/soak.sh runs it on demand for minutes; the hil_soak_* tests for
# 20 s so that it keeps working). PROTOCOL: odrive or cia402.
#
# Two simulated drives (`roam drive-sim`), the streamer (`roam stream`, the ellipse scene, no
# stop at the goal: --tolerance 0, so it streams for all SECONDS, first moving, then holding at
# the attractor) and the cangen flood of the bus_noise cases (unknown IDs, extended frames,
# malformed frames on the IDs the streamer listens to) for SECONDS. Reports the streamer's
# cycles, overruns, drops (kernel receive-queue drops, refused transmissions), faults and
# malformed frames, the bus's frame count, and the streamer's anonymous resident memory at 10 s
# and its largest after (it allocates nothing after start-up). Passes when the streamer ran the
# whole time without a fault or a missed heartbeat, no frame was dropped and (release build)
# the memory did not grow. The watchdogs allow 500-600 ms (below: the VM's stalls).
CASE=soak_$4
. "$(dirname "$0")/case_lib.sh"
PROTOCOL=$4
SECONDS_=$5
[[ $SECONDS_ =~ ^[0-9]+$ && $SECONDS_ -ge 15 ]] || fail "SECONDS must be a whole number >= 15 (got '$SECONDS_')"
use_shm

case $PROTOCOL in
  odrive)
    start_sim --node 0 --node 1 --start-turns 0=1 --start-turns 1=-1 --watchdog-timeout-ms 500
    flood_odrive
    STREAM_ARGS=(--axis x=0 --axis y=1 --drive-watchdog-ms 500)  # the simulator's, proven at arm time
    ;;
  cia402)
    start_sim --protocol cia402 --node 2 --node 3 --start-turns 2=1 --start-turns 3=-1
    flood_cia402
    STREAM_ARGS=(--protocol cia402 --axis x=2 --axis y=3 --rpdo-timeout-ms 600 --master-heartbeat-timeout-ms 600)
    ;;
  *) fail "PROTOCOL must be odrive or cia402 (got '$PROTOCOL')" ;;
esac
sleep 0.3

rx_frames() { awk '/RX:/ {getline; print $2; exit}' < <(ip -s link show vcan0); }
# anonymous resident memory (heap, stacks; not the binary's pages, which come in as new code runs)
rss_kib() { awk '/^RssAnon:/ {print $2}' "/proc/$1/status" 2> /dev/null; }
bus0=$(rx_frames)
# The watchdogs allow 500-600 ms (the streamer's heartbeat monitor 250 ms by default, the drives'
# watchdog, RPDO timer and master-heartbeat consumer 200-300 ms in the cases), as STREAM_VM_OPTS
# allows 500 ms between cycles: over minutes the emulated VM stalls for 300 ms now and then
# (measured: a 306 ms wake-up in a 5-minute run faulted it on heartbeat loss). The soak reports
# those stalls (wake-up latency, cycle period max) instead of dying on them; the latency of each
# watchdog is the HIL cases' business.
STREAM_ARGS+=(--heartbeat-timeout-ms 500)
"$BIN/roam" stream "${STREAM_VM_OPTS[@]}" "${STREAM_ARGS[@]}" --iface vcan0 \
  --scene "$SRC/examples/scenes/ellipse_2d.json" --rate-hz "$RATE_HZ" --turns-per-unit 0.5 --tolerance 0 \
  --duration-s "$SECONDS_" > "$OUT.stream.out" 2>&1 &
STREAM=$!
PIDS+=($STREAM)
sleep 10
rss_start=$(rss_kib $STREAM)
rss_max=$rss_start
while kill -0 $STREAM 2> /dev/null; do
  r=$(rss_kib $STREAM)
  [[ -n $r && $r -gt ${rss_max:-0} ]] && rss_max=$r
  sleep 1
done
wait $STREAM
rc=$?
bus1=$(rx_frames)
stop_sim
cat "$OUT.stream.out" >&2

summary=$OUT.summary
{
  echo "soak $PROTOCOL: $SECONDS_ s at $RATE_HZ Hz (sanitized: ${ROAM_HIL_SANITIZED:-0}), stream exit $rc"
  grep -E "^roam stream: stopped|^cycles |^cycle period|^wake-up|^compute|^axis |^bus |^master " "$OUT.stream.out"
  echo "frames on the bus: $((bus1 - bus0))"
  echo "anonymous resident memory: ${rss_start:-?} KiB at 10 s, at most ${rss_max:-?} KiB after"
} > "$summary"
cat "$summary"

[ $rc -eq 0 ] || fail "roam stream exited $rc"
grep -q "stopped: duration" "$OUT.stream.out" || fail "the streamer did not run for the whole $SECONDS_ s"
grep -q "faults: none" "$OUT.stream.out" || fail "a fault was latched"
grep -Eq "kernel rx drops 0, error frames 0" "$OUT.stream.out" || fail "frames were dropped or error frames seen"
grep -Eq "tx dropped 0 " "$OUT.stream.out" || fail "transmissions were dropped"
[ "$(grep -c '^axis .*misses 0,' "$OUT.stream.out")" -eq 2 ] || fail "heartbeats were missed"
grep -Eq "^axis .*malformed [1-9]" "$OUT.stream.out" || fail "no malformed frame reached the streamer (the flood did not happen)"
[[ -n $rss_start && -n $rss_max ]] || fail "could not read the streamer's memory"
# A few pages of slack (stack, lazily touched pages); an allocation per cycle would be megabytes.
# Release build only: under ASan the sanitizer's own bookkeeping grows by megabytes in a run
# that allocates nothing (the release binary, traced with a malloc-counting LD_PRELOAD, made
# no allocation between start-up and the final report).
if [ "${ROAM_HIL_SANITIZED:-0}" != 1 ]; then
  [ $((rss_max - rss_start)) -le 256 ] || fail "anonymous resident memory grew by $((rss_max - rss_start)) KiB"
fi
note "pass"
