# shellcheck shell=bash
# scripts/vm/common.sh — what every part of scripts/vcan-run.sh uses: its messages, the check
# for a needed tool, shell quoting. Sourced by scripts/vcan-run.sh first, before the other parts.
#
# A sourced file, not a program: die() must end the whole harness with status 125, whichever
# part it is called from, and an executable could only end itself.
#
# Functions
#   die MSG...           "roam: vcan-run: MSG" on stderr, exit 125 (the harness failed)
#   note MSG...          the same message, only with ROAM_VM_VERBOSE=1; returns 0
#   need TOOL PACKAGE    die unless TOOL is on PATH, naming the Debian package to install
#   shq STRING           sets REPLY to STRING as one single-quoted shell word
[[ ${BASH_SOURCE[0]} != "$0" ]] || { echo "roam: $0: a part of scripts/vcan-run.sh, to be sourced by it" >&2; exit 125; }

die() {
  echo "roam: vcan-run: $*" >&2
  exit 125
}

note() {
  [[ ${ROAM_VM_VERBOSE:-0} == 1 ]] && echo "roam: vcan-run: $*" >&2
  return 0
}

need() {
  local tool=$1 package=$2
  command -v "$tool" > /dev/null || die "$tool not found (install the Debian package $package: scripts/deps.sh hil)"
}

# Sets REPLY to $1 as a single-quoted shell word, safe to source whatever the string holds.
# (No command substitutions here and below where avoidable: every fork costs on a busy machine.)
shq() {
  REPLY="'${1//\'/\'\\\'\'}'"
}
