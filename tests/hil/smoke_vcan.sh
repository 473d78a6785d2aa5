#!/usr/bin/env bash
# HIL smoke test: proves that real SocketCAN works on the interface (default vcan0).
#   scripts/vcan-run.sh --vm -- tests/hil/smoke_vcan.sh [IFACE [VAR=value]]
# The interface is a vcan (ip -details), candump -L logs exactly the frames cansend sent
# (classic, extended, remote, empty and CAN FD frames), in order; VAR has the value in the
# environment, if given. Exit 0 on success, 1 otherwise.
set -euo pipefail

ifc=${1:-vcan0}
fail() {
  echo "smoke_vcan: FAIL: $*" >&2
  exit 1
}
# VAR=value: a caller that wants to see its environment arrive (tests/hil/CMakeLists.txt).
if (($# >= 2)); then
  var=${2%%=*}
  [[ ${!var-(unset)} == "${2#*=}" ]] || fail "environment: $var is '${!var-(unset)}', not '${2#*=}'"
fi
for tool in ip candump cansend; do
  command -v "$tool" > /dev/null || fail "$tool not found (can-utils, iproute2)"
done

details=$(ip -details link show dev "$ifc") || fail "no interface $ifc"
grep -q 'link/can' <<< "$details" || fail "$ifc is not a CAN link: $details"
grep -Eq '^ +vcan( |$)' <<< "$details" || fail "$ifc is not a vcan: $details"
grep -q '[<,]UP[,>]' <<< "$details" || fail "$ifc is not up: $details"

work=$(mktemp -d "${TMPDIR:-/tmp}/roam-smoke-vcan.XXXXXX")
dump_pid=
cleanup() {
  if [[ -n $dump_pid ]]; then kill "$dump_pid" 2> /dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM   # a timeout: clean up all the same

candump -L "$ifc" > "$work/log" 2> "$work/candump.err" &
dump_pid=$!

# candump gives no sign that its socket is bound: send a marker frame until it shows up.
marker=7FF#AA55
for ((i = 0; ; i++)); do
  ((i < 100)) || fail "candump did not log the marker frame within 10 s: $(cat "$work/candump.err")"
  cansend "$ifc" "$marker"
  grep -q " $ifc $marker\$" "$work/log" && break
  sleep 0.1
done

frames=(
  123#DEADBEEF        # classic, standard ID
  1ABCDEF0#0011223344556677   # extended ID, 8 bytes
  456#R               # remote frame
  321#                # no data
  0AB##500112233445566778899AABBCCDDEEFF   # CAN FD: flags BRS and FDF (set by the kernel on FD frames), 16 bytes
  7FE#01
)
for f in "${frames[@]}"; do
  cansend "$ifc" "$f" || fail "cansend $ifc $f failed"
done

# What candump -L logged after the last marker frame, without the timestamps.
expected=$(for f in "${frames[@]}"; do echo "$ifc $f"; done)
got=
for ((i = 0; i < 100; i++)); do
  got=$(awk -v m="$ifc $marker" '{line = $2 " " $3} line == m {n = 0; delete out; next} {out[++n] = line}
                                 END {for (k = 1; k <= n; k++) print out[k]}' "$work/log")
  [[ $got == "$expected" ]] && break
  sleep 0.1
done
kill "$dump_pid"
wait "$dump_pid" 2> /dev/null || true
dump_pid=
if [[ $got != "$expected" ]]; then
  echo "expected:" >&2
  echo "$expected" >&2
  echo "logged by candump -L:" >&2
  cat "$work/log" >&2
  fail "candump did not log exactly the frames sent"
fi
# Every logged line has the -L form: (seconds.microseconds) iface frame.
grep -Evq '^\([0-9]+\.[0-9]{6}\) [^ ]+ [^ ]+$' "$work/log" && fail "unexpected candump -L line: $(grep -Ev '^\([0-9]+\.[0-9]{6}\) [^ ]+ [^ ]+$' "$work/log" | head -n 1)"

echo "smoke_vcan: OK: $ifc is a vcan; candump -L logged the ${#frames[@]} frames cansend sent ($(uname -r))"
