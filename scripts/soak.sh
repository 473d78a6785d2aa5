#!/usr/bin/env bash
# The soak run, on demand: `roam stream` to two simulated drives (`roam drive-sim`) under a
# cangen flood, on real SocketCAN (vcan; in the VM where this kernel has no CAN), for minutes.
#
#   scripts/soak.sh [MINUTES] [PROTOCOL] [PRESET]
#     MINUTES   per protocol, default 5
#     PROTOCOL  odrive, cia402 or both (the default)
#     PRESET    release (the default) or sanitize (roam built with ASan + UBSan)
#
# Builds roam with the preset, then runs tests/hil/soak_run.sh (what it does and checks is in
# its header) once per protocol; each run prints its summary: cycles, overruns, drops, faults,
# malformed frames, frames on the bus, the streamer's cycle-time statistics and resident memory.
# The outputs stay in <build dir>/soak/ (soak_<protocol>.stream.out, .summary, .sim.err, and
# soak-<protocol>-harness.log: everything the run printed on stderr). Exit status 0 when every
# run passed. The ctest tests hil_soak_odrive/hil_soak_cia402 run the same for 20 s each.
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=${1:-5}
protocol=${2:-both}
preset=${3:-release}
[[ $minutes =~ ^[0-9]+$ && $minutes -ge 1 ]] || { echo "roam: soak.sh: MINUTES must be a whole number >= 1 (got '$minutes')" >&2; exit 2; }
case $protocol in
  both) protocols=(odrive cia402) ;;
  odrive | cia402) protocols=("$protocol") ;;
  *) echo "roam: soak.sh: PROTOCOL must be odrive, cia402 or both (got '$protocol')" >&2; exit 2 ;;
esac
case $preset in
  release) build=build sanitized=0 ;;
  sanitize) build=build-sanitize sanitized=1 ;;
  *) echo "roam: soak.sh: PRESET must be release or sanitize (got '$preset')" >&2; exit 2 ;;
esac

scripts/deps.sh hil
scripts/configure.sh "$preset" > /dev/null
cmake --build --preset "$preset" --target roam

export ROAM_HIL_SANITIZED=$sanitized
if [ "$sanitized" = 1 ]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
fi
seconds=$((minutes * 60))
artifacts=$PWD/$build/soak
mkdir -p "$artifacts"
status=0
for p in "${protocols[@]}"; do
  echo "== soak: $p for $minutes min ($preset build; outputs in $artifacts/)"
  # (not soak_$p.*: soak_run.sh clears those when it starts)
  log=$artifacts/soak-$p-harness.log
  if scripts/vcan-run.sh --timeout-s $((seconds + 120)) -- \
       tests/hil/soak_run.sh "$PWD/$build/bin" "$artifacts" "$PWD" "$p" "$seconds" 2> "$log"; then
    result=pass
  else
    result="FAIL ($( (grep -m1 'FAIL' "$log" || tail -n 1 "$log") 2> /dev/null || true))"
    status=1
  fi
  echo "soak $p: $result"
done
exit $status
