#!/usr/bin/env bash
# vcan-run.sh: run a command with real SocketCAN virtual CAN interfaces (vcan), natively or in a VM.
#
#   scripts/vcan-run.sh [--iface NAME]... [--timeout-s S] [--vm|--native] [--cwd DIR] -- CMD [ARGS...]
#
# Creates the CAN interfaces (default vcan0; the first --iface replaces it, more --iface add
# interfaces), brings them and lo up, runs CMD ARGS as root in the current directory (or DIR) and
# exits with CMD's exit status. CMD's stdout and stderr are this script's; its stdin is /dev/null.
# The interfaces live in a network namespace of their own (natively) or in the VM: nothing else
# sees them, parallel runs do not share a bus, and they vanish with CMD, as does whatever CMD
# leaves running. There is no other network in there (only lo).
#
# Modes
#   (default)  native if the running kernel can create a vcan interface, else the VM
#   --native   on the running kernel, in new network and PID namespaces (unshare; as root, or
#              else in a user namespace, which needs the vcan module loaded). CMD gets the whole
#              environment. 125 if this kernel cannot.
#   --vm       always the VM, even where native would work (keeps the VM path tested)
#   The VM is qemu-system-x86_64 (software emulation, no KVM needed) booting Debian's own kernel,
#   which has can, can-raw, can-dev and vcan as modules. It sees the host's file system at the
#   same paths (a read-only 9p share of /), so host binaries, can-utils and iproute2 just work.
#   Writable, at their host paths: the repository holding this script, the working directory's
#   tree, /tmp and $TMPDIR, and the directories in ROAM_VM_SHARE; writes there reach the host
#   (files owned by whoever runs this script).
#   The rest is read-only; /run, /dev/shm are empty tmpfs. Environment passed to CMD: PATH,
#   HOME, USER, LOGNAME, LANG, LANGUAGE, LC_*, TZ, TERM, TMPDIR, every ROAM_*, ASAN_OPTIONS,
#   UBSAN_OPTIONS, LSAN_OPTIONS, TSAN_OPTIONS, MSAN_OPTIONS, and the names in ROAM_VM_PASSENV.
#   The protocol modules can-bcm, can-gw, can-isotp, can-j1939 and vxcan load on demand
#   (socket(), ip link add); `modprobe` run by CMD itself does not work in the VM.
#
# Options
#   --iface NAME     CAN interface to create (vcan), repeatable; at most 15 characters
#   --timeout-s S    CMD's time limit in seconds (default 300); the VM's boot is not counted
#   --cwd DIR        run CMD in DIR instead of the current directory
#
# Exit status: CMD's; 124 when CMD ran longer than --timeout-s (TERM, then KILL 10 s later);
# 125 when the harness failed (bad usage, VM does not boot, kernel package unavailable, native
# impossible with --native, ...), with a message on stderr saying what failed. When CMD fails
# in the VM and the VM's console holds more than the usual (a kernel oops, say), that is shown.
#
# Environment
#   ROAM_VM_CACHE       cache of the kernel and initramfs (default ${XDG_CACHE_HOME:-$HOME/.cache}/roam/vm);
#                       remove it to pick up a newer kernel
#   ROAM_VM_KERNEL_PKG  kernel package to use (default: the one linux-image-amd64 depends on,
#                       as -unsigned, e.g. linux-image-6.1.0-58-amd64-unsigned)
#   ROAM_VM_MEM         VM memory in MiB (default 1024)
#   ROAM_VM_SMP         VM CPUs (default 1: 2 were no faster on a quiet machine, 1.4-2 times
#                       slower on a busy one)
#   ROAM_VM_BOOT_TIMEOUT seconds the VM may take beyond --timeout-s to boot and stop (default 120)
#   ROAM_VM_SHARE       more host directories to make writable in the VM, separated by ':'
#   ROAM_VM_PASSENV     more environment variable names to pass into the VM, separated by spaces
#   ROAM_VM_VERBOSE=1   print the VM's console (kernel, init's progress with times) to stderr
#   ROAM_VM_KEEP=1      keep the VM's scratch directory (console.log, qemu.log, run.sh, status)
#
# Needs: iproute2, util-linux (unshare); for the VM: qemu-system-x86, busybox-static, cpio, kmod,
# apt (once, to fetch the kernel); scripts/deps.sh hil installs them all. The first VM run
# downloads the kernel package with `apt-get download` (70 MB) and keeps what it needs (the
# uncompressed kernel and 20 modules, 65 MB) in the cache; it is never installed. The initramfs
# (static busybox, the modules, scripts/vm/init.sh) is rebuilt when one of those changes.
#
# Files: this script is the front end (arguments, the native run in namespaces, the choice of
# mode); a VM run is in scripts/vm/, one job per file, each sourced by this script: fetch-kernel.sh
# (the kernel and its modules, cached), build-initramfs.sh (the initramfs around init.sh),
# boot.sh (qemu, the shares, the command's environment and output, the exit status); common.sh
# holds the messages and quoting all of them use.
#
# Time, measured on a 2-core x86-64 VM (Debian 12, qemu 7.2 TCG, kernel 6.1.0-58):
# `vcan-run.sh --vm -- true` takes 2.3-2.7 s in total on a quiet machine, and CMD starts 2.2-2.6 s
# after the call: qemu and firmware to the kernel's first line about 0.5 s, kernel to /init
# 1.2-1.6 s, modules 0.2, 9p mounts 0.15, interfaces 0.2, starting CMD 0.2 (ROAM_VM_VERBOSE=1
# shows the guest's part); the reset and exit take 0.1 s. With other builds on the machine
# (load 4-7) it took 3-7 s, typically 4-6 s. The smoke test (tests/hil/smoke_vcan.sh) takes 4 s
# in all. CMD's output goes over virtio, not the serial console: `seq 1 1000000` (6.9 MB) took
# 8 s in all on the busy machine. The first run adds 30-40 s (download, unpack, initramfs).
# Natively there is no VM: unshare and ip, milliseconds.
set -euo pipefail

readonly DEFAULT_TIMEOUT_S=300
# kmod and iproute2 live in sbin, which a normal user's PATH lacks. CMD gets the caller's PATH.
readonly caller_path=$PATH
export PATH="$PATH:/usr/sbin:/sbin"

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
readonly script_dir

# shellcheck source=vm/common.sh
. "$script_dir/vm/common.sh" || { echo "roam: vcan-run: $script_dir/vm/common.sh is missing" >&2; exit 125; }

# usage [STATUS]: the synopsis on stderr; 125 (a harness error) unless asked for with --help.
usage() {
  sed -n '4p' "${BASH_SOURCE[0]}" | sed 's/^# *//' >&2
  echo "see the header of ${BASH_SOURCE[0]} for the manual" >&2
  exit "${1:-125}"
}

# ---------------------------------------------------------------------------------------------
# Arguments

ifaces=()
timeout_s=$DEFAULT_TIMEOUT_S
mode=auto
run_dir=
while (($#)); do
  case $1 in
    --iface) (($# >= 2)) || usage; ifaces+=("$2"); shift 2 ;;
    --iface=*) ifaces+=("${1#*=}"); shift ;;
    --timeout-s) (($# >= 2)) || usage; timeout_s=$2; shift 2 ;;
    --timeout-s=*) timeout_s=${1#*=}; shift ;;
    --cwd) (($# >= 2)) || usage; run_dir=$2; shift 2 ;;
    --cwd=*) run_dir=${1#*=}; shift ;;
    --vm) mode=vm; shift ;;
    --native) mode=native; shift ;;
    -h | --help) usage 0 ;;
    --) shift; break ;;
    *) echo "roam: vcan-run: unknown argument '$1' (the command goes after --)" >&2; usage ;;
  esac
done
(($#)) || { echo "roam: vcan-run: no command given" >&2; usage; }
((${#ifaces[@]})) || ifaces=(vcan0)

for ifc in "${ifaces[@]}"; do
  # Interface names go into ip's batch file in the VM: keep them plain.
  [[ $ifc =~ ^[A-Za-z0-9_][A-Za-z0-9_.-]{0,14}$ && $ifc != lo ]] ||
    die "bad interface name '$ifc' (letters, digits, _ . -; at most 15 characters)"
done
[[ $(printf '%s\n' "${ifaces[@]}" | sort | uniq -d) == "" ]] || die "an interface is given twice"
if ! [[ $timeout_s =~ ^[0-9]{1,7}$ ]] || ((10#$timeout_s == 0)); then
  die "--timeout-s wants a positive whole number of seconds, not '$timeout_s'"
fi
timeout_s=$((10#$timeout_s))
if [[ -n $run_dir ]]; then
  [[ -d $run_dir ]] || die "--cwd $run_dir: no such directory"
  run_dir=$(cd "$run_dir" && pwd)
else
  run_dir=$PWD
fi

# ---------------------------------------------------------------------------------------------
# Native: a network namespace of our own with the interfaces in it.

unshare_flags=()

# True if this kernel creates vcan interfaces for us; sets unshare_flags. The probe runs in
# namespaces like the real run's, so there is nothing to clean up.
native_possible() {
  command -v ip > /dev/null && command -v unshare > /dev/null || return 1
  # A network namespace for the interfaces; a PID namespace (with its /proc) so that whatever
  # CMD leaves running dies with it, also when this script is killed (--kill-child).
  unshare_flags=(--net --pid --fork --kill-child --mount-proc)
  if ((EUID == 0)); then
    modprobe -q vcan 2> /dev/null || true
  else
    unshare_flags=(--user --map-root-user "${unshare_flags[@]}")
  fi
  unshare "${unshare_flags[@]}" -- ip link add dev roamprobe0 type vcan > /dev/null 2>&1
}

# PID 1 of the namespaces: $1 timeout(1), $2 seconds, $3 directory, $4 PATH for CMD, then the
# interfaces, --, the command. It stays the parent (no exec): when it exits, the kernel ends
# everything else in there.
# shellcheck disable=SC2016  # expanded by the inner bash
readonly NATIVE_INNER='
timeout_bin=$1 t=$2 dir=$3 cmd_path=$4; shift 4
ip link set dev lo up || exit 125
while [ "$1" != -- ]; do
  { ip link add dev "$1" type vcan && ip link set dev "$1" up; } ||
    { echo "roam: vcan-run: cannot create $1" >&2; exit 125; }
  shift
done
shift
cd "$dir" || { echo "roam: vcan-run: cannot enter $dir" >&2; exit 125; }
PATH=$cmd_path "$timeout_bin" --kill-after=10 "$t" "$@" < /dev/null
'

run_native() {
  local start=$SECONDS rc=0
  unshare "${unshare_flags[@]}" -- bash -c "$NATIVE_INNER" vcan-run "$(type -P timeout)" "$timeout_s" \
    "$run_dir" "$caller_path" "${ifaces[@]}" -- "$@" || rc=$?
  # Killed after ignoring TERM: still a timeout.
  if ((rc == 137 && SECONDS - start >= timeout_s)); then rc=124; fi
  exit "$rc"
}

# ---------------------------------------------------------------------------------------------
# VM: the parts in scripts/vm/, read only when a VM runs.

load_vm() {
  local part
  for part in fetch-kernel build-initramfs boot; do
    # shellcheck source=/dev/null
    . "$script_dir/vm/$part.sh" || die "$script_dir/vm/$part.sh is missing"
  done
}

# ---------------------------------------------------------------------------------------------

case $mode in
  native)
    native_possible || die "--native: this kernel cannot create vcan interfaces here (no vcan module, no CAN, or not root: $(uname -r))"
    run_native "$@"
    ;;
  auto)
    if native_possible; then
      note "native: the running kernel has vcan"
      run_native "$@"
    fi
    note "VM: the running kernel cannot create vcan interfaces"
    load_vm
    run_vm "$@"
    ;;
  vm) load_vm; run_vm "$@" ;;
esac
