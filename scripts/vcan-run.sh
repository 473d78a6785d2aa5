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
# Loaded at boot by init.sh (keep the lists in step); on-demand ones are only packed.
readonly BOOT_MODULES=(virtio_pci virtio_console 9pnet_virtio 9p can can_raw can_dev vcan)
readonly ONDEMAND_MODULES=(can_bcm can_gw can_isotp can_j1939 vxcan)
# Fixed: nothing from the caller goes on the kernel command line. Under emulation on a busy host
# the TSC and local APIC timer calibrate badly (time ran 15 times too fast once): the clock is the
# HPET, which follows the host's time. ACPI stays (the HPET is found through it), but not for PCI
# interrupt routing, which costs 1 s of AML interpretation. No crypto self-tests (0.3 s), no
# read-only kernel data and its W+X check (0.2 s; a throwaway VM), less probing.
# console=ttyS0 is a log file on the host.
readonly KERNEL_CMDLINE="console=ttyS0 quiet panic=-1 clocksource=hpet pci=noacpi cryptomgr.notests \
rodata=off mitigations=off no_timer_check i8042.noaux i8042.nokbd i8042.nopnp 8250.nr_uarts=1"

# kmod and iproute2 live in sbin, which a normal user's PATH lacks. CMD gets the caller's PATH.
readonly caller_path=$PATH
export PATH="$PATH:/usr/sbin:/sbin"

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
readonly script_dir

die() {
  echo "roam: vcan-run: $*" >&2
  exit 125
}

note() {
  [[ ${ROAM_VM_VERBOSE:-0} == 1 ]] && echo "roam: vcan-run: $*" >&2
  return 0
}

usage() {
  sed -n '3p' "${BASH_SOURCE[0]}" | sed 's/^# *//' >&2
  echo "see the header of ${BASH_SOURCE[0]} for the manual" >&2
  exit 125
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
    -h | --help) usage ;;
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
# VM: the kernel and the initramfs, cached

cache=${ROAM_VM_CACHE:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/roam/vm}
kdir=
kernel_image=
kver=
initrd=

# The kernel package: the one Debian's metapackage currently points to, made -unsigned
# (same kernel, no secure-boot signature, its own package), else the newest 6.1 one.
find_kernel_pkg() {
  local dep
  dep=$(apt-cache depends linux-image-amd64 2> /dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n 1 || true)
  if [[ -n $dep ]] && apt-cache show "$dep-unsigned" > /dev/null 2>&1; then
    echo "$dep-unsigned"
    return
  fi
  apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64-unsigned$' 2> /dev/null |
    awk '{print $1}' | sort -V | tail -n 1 || true
}

# Reads an unsigned little-endian integer of $3 bytes at offset $2 of file $1.
read_le() {
  od -An -t "u$3" -j "$2" -N "$3" "$1" | tr -d ' \n'
}

# Decompresses the kernel proper out of a bzImage (boot protocol >= 2.08: payload offset and
# length in the header). qemu boots that ELF directly through its PVH entry point, which skips
# the firmware's real-mode setup and the decompression under emulation: about 3 s less per boot.
# Returns 1 (and the bzImage is used) when anything does not fit.
extract_vmlinux() {
  local bz=$1 out=$2 setup_sects version offset length magic size
  version=$(read_le "$bz" $((0x206)) 2)
  ((version >= 0x208)) || return 1
  setup_sects=$(read_le "$bz" $((0x1f1)) 1)
  ((setup_sects > 0)) || setup_sects=4
  offset=$(($(read_le "$bz" $((0x248)) 4) + (setup_sects + 1) * 512))
  length=$(read_le "$bz" $((0x24c)) 4)
  magic=$(od -An -t x1 -j "$offset" -N 4 "$bz" | tr -d ' \n')
  local -a unpack
  case $magic in
    fd377a58) unpack=(xz -dc) ;;
    1f8b*) unpack=(gzip -dc) ;;
    28b52ffd) unpack=(zstd -dcq) ;;
    *) return 1 ;;
  esac
  command -v "${unpack[0]}" > /dev/null || unpack=(busybox "${unpack[@]}")
  # The decompressors complain about the 4-byte size the kernel build appends: check the
  # result instead of their status.
  tail -c +$((offset + 1)) "$bz" | head -c "$length" | "${unpack[@]}" > "$out" 2> /dev/null || true
  size=$(read_le "$bz" $((offset + length - 4)) 4)
  [[ $(od -An -t x1 -N 4 "$out" | tr -d ' \n') == 7f454c46 && $(stat -c %s "$out") == "$size" ]]
}

# Downloads kernel package $1 and keeps what the VM needs in $cache/kernel/<package>_<version>.
fetch_kernel() {
  local pkg=$1 tmp modroot name f rel m kind
  local -a apt_opts=(-q)
  # As root, apt drops to user _apt, who cannot write here.
  ((EUID == 0)) && apt_opts+=(-o APT::Sandbox::User=root)
  need apt-get apt
  need dpkg-deb dpkg
  need depmod kmod
  need modprobe kmod
  echo "roam: vcan-run: fetching the VM kernel ($pkg, once; cached in $cache)" >&2
  tmp=$(mktemp -d "$cache/tmp.XXXXXX") || die "cannot write to the cache $cache"
  if ! (cd "$tmp" && apt-get "${apt_opts[@]}" download "$pkg") > "$tmp/apt.log" 2>&1; then
    # Stale package lists name versions the mirror no longer has.
    if ((EUID == 0)) && apt-get -qq update > /dev/null 2>&1 &&
      (cd "$tmp" && apt-get "${apt_opts[@]}" download "$pkg") > "$tmp/apt.log" 2>&1; then
      :
    else
      tail -n 5 "$tmp/apt.log" >&2
      rm -rf "$tmp"
      die "cannot download the kernel package $pkg (apt-get download failed; try apt-get update)"
    fi
  fi
  dpkg-deb -x "$tmp"/*.deb "$tmp/root" || { rm -rf "$tmp"; die "cannot unpack $tmp/*.deb"; }
  # Newer packages ship /usr/lib/modules; depmod and modprobe -d look in <root>/lib/modules.
  [[ -e $tmp/root/lib || ! -d $tmp/root/usr/lib/modules ]] || ln -s usr/lib "$tmp/root/lib"
  modroot=$tmp/root/lib/modules
  kver=
  for f in "$modroot"/*/; do
    [[ -d $f ]] && kver=$(basename "$f") && break
  done
  [[ -n $kver && -f $tmp/root/boot/vmlinuz-$kver ]] || { rm -rf "$tmp"; die "$pkg holds no kernel and modules"; }

  name=$(basename "$tmp"/*.deb .deb)
  mkdir -p "$tmp/k/lib/modules/$kver"
  echo "$kver" > "$tmp/k/kver"
  cp "$tmp/root/boot/config-$kver" "$tmp/k/config"
  if grep -q '^CONFIG_PVH=y' "$tmp/k/config" && extract_vmlinux "$tmp/root/boot/vmlinuz-$kver" "$tmp/k/vmlinux"; then
    :
  else
    rm -f "$tmp/k/vmlinux"
    cp "$tmp/root/boot/vmlinuz-$kver" "$tmp/k/vmlinuz"
  fi
  # The modules we load and what they depend on, at their paths; depmod runs on the initramfs.
  depmod -b "$tmp/root" "$kver" || { rm -rf "$tmp"; die "depmod failed on $pkg"; }
  for m in "${BOOT_MODULES[@]}" "${ONDEMAND_MODULES[@]}"; do
    if ! modprobe -d "$tmp/root" -S "$kver" --show-depends "$m" > "$tmp/deps" 2> /dev/null; then
      [[ " ${BOOT_MODULES[*]} " != *" $m "* ]] || { rm -rf "$tmp"; die "kernel $kver has no module $m"; }
      continue
    fi
    while read -r kind f _; do
      [[ $kind == insmod ]] || continue
      rel=${f#"$modroot/$kver/"}
      mkdir -p "$tmp/k/lib/modules/$kver/$(dirname "$rel")"
      cp "$f" "$tmp/k/lib/modules/$kver/$rel"
    done < "$tmp/deps"
  done
  cp "$modroot/$kver"/modules.{order,builtin,builtin.modinfo} "$tmp/k/lib/modules/$kver/" 2> /dev/null || true
  touch "$tmp/k/.complete"
  mkdir -p "$cache/kernel"
  rm -rf "${cache:?}/kernel/$name"
  mv "$tmp/k" "$cache/kernel/$name"
  rm -rf "$tmp"
}

# Sets kdir to the newest cached kernel (of package $1, if given), or to nothing.
find_cached_kernel() {
  local pkg=$1 d
  local -a found=()
  for d in "$cache"/kernel/"${pkg:-linux-image-}"*/; do
    [[ -e $d/.complete ]] || continue
    d=${d%/}
    [[ -z $pkg || ${d##*/} == "${pkg}_"* ]] && found+=("$d")
  done
  case ${#found[@]} in
    0) kdir= ;;
    1) kdir=${found[0]} ;;
    *) kdir=$(printf '%s\n' "${found[@]}" | sort -V | tail -n 1) ;;
  esac
}

# Sets kdir, kver, kernel_image: a cached kernel if there is one (no apt at all then).
select_kernel() {
  local pkg=${ROAM_VM_KERNEL_PKG:-}
  find_cached_kernel "$pkg"
  if [[ -z $kdir ]]; then
    if [[ -z $pkg ]]; then
      need apt-cache apt
      pkg=$(find_kernel_pkg)
      # A fresh machine may have no package lists yet (as root, fetch them once).
      if [[ -z $pkg ]] && ((EUID == 0)) && apt-get -qq update > /dev/null 2>&1; then
        pkg=$(find_kernel_pkg)
      fi
      [[ -n $pkg ]] || die "no Debian kernel package found (apt-cache search linux-image-*-amd64-unsigned; run apt-get update?)"
    fi
    fetch_kernel "$pkg"
    find_cached_kernel "$pkg"
    [[ -n $kdir ]] || die "the kernel of $pkg did not land in $cache/kernel"
  fi
  read -r kver < "$kdir/kver"
  kernel_image=$kdir/vmlinux
  [[ -f $kernel_image ]] || kernel_image=$kdir/vmlinuz
}

# Sets initrd: busybox, init.sh and the modules as an uncompressed cpio (decompressing costs
# more under emulation than loading 3 MB), rebuilt when its inputs' hash changes.
prepare_initramfs() {
  local bb hash st
  bb=$(command -v busybox) || die "busybox not found (install busybox-static)"
  [[ -r $script_dir/vm/init.sh ]] || die "$script_dir/vm/init.sh is missing"
  # The inputs (this script builds it too) by identity: size, time, inode; cheaper than content.
  hash=$({
    echo "$kdir ${BOOT_MODULES[*]} ${ONDEMAND_MODULES[*]}"
    stat -L -c '%n %s %Y %i' "$bb" "$script_dir/vm/init.sh" "${BASH_SOURCE[0]}"
  } | sha256sum)
  initrd=$cache/initramfs-${hash:0:16}.cpio
  if [[ -s $initrd ]]; then
    touch "$initrd"   # recently used: not collected below
    return
  fi
  note "building the initramfs $initrd"
  need cpio cpio
  need depmod kmod
  # ldd fails on a static binary, saying so.
  [[ $(LC_ALL=C ldd "$bb" 2>&1 || true) =~ not\ a\ dynamic\ executable|statically\ linked ]] ||
    die "$bb is linked dynamically; the VM needs busybox-static"
  st=$(mktemp -d "$cache/tmp.XXXXXX") || die "cannot write to the cache $cache"
  mkdir -p "$st"/{bin,dev,proc,sys,newroot,scratch,tmp,lib/modules}
  ln -s bin "$st/sbin"   # the kernel runs /sbin/modprobe for on-demand modules
  # busybox --install links the applets to its own canonical path: put it there, one fork.
  local real
  real=$(readlink -f "$bb")
  mkdir -p "$st${real%/*}"
  cp "$bb" "$st$real"
  "$bb" --install -s "$st/bin" || true
  if [[ $(readlink "$st/bin/sh") != "$real" ]]; then
    rm -rf "$st"
    die "busybox --install did not link the applets"
  fi
  [[ -e $st/bin/busybox ]] || ln -s "$real" "$st/bin/busybox"
  cp "$script_dir/vm/init.sh" "$st/init"
  chmod 755 "$st/init"
  cp -r "$kdir/lib/modules/$kver" "$st/lib/modules/"
  depmod -b "$st" "$kver" || { rm -rf "$st"; die "depmod failed for the initramfs"; }
  (cd "$st" && find . | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) > "$st.cpio" ||
    { rm -rf "$st" "$st.cpio"; die "cpio failed"; }
  mv "$st.cpio" "$initrd"
  rm -rf "$st"
  # Images of other versions of these inputs, unused for an hour (each use touches its image).
  find "$cache" -maxdepth 1 -name 'initramfs-*.cpio' ! -name "${initrd##*/}" -mmin +60 -delete 2> /dev/null || true
}

# ---------------------------------------------------------------------------------------------
# VM: the run

scratch=
qemu_pid=
relay_pids=()

cleanup() {
  if [[ -n $qemu_pid ]]; then
    kill -TERM "$qemu_pid" 2> /dev/null   # timeout(1), which passes it on to qemu
    wait "$qemu_pid" 2> /dev/null
  fi
  if ((${#relay_pids[@]})); then kill "${relay_pids[@]}" 2> /dev/null; fi
  if [[ -n $scratch && ${ROAM_VM_KEEP:-0} == 1 ]]; then
    echo "roam: vcan-run: kept the VM's scratch directory $scratch" >&2
  elif [[ -n $scratch ]]; then
    rm -rf "$scratch"
  fi
  return 0
}

on_signal() {
  echo "roam: vcan-run: interrupted (signal $1)" >&2
  cleanup
  trap - EXIT
  exit $((128 + $1))
}

# Sets shares: the writable directories, canonical, existing, not /, none inside another.
writable_shares() {
  local repo=${script_dir%/*} p q keep
  # The repository holding this script (its parent directory when git is not around).
  [[ -e $repo/.git ]] || repo=$(git -C "$script_dir" rev-parse --show-toplevel 2> /dev/null) || repo=${script_dir%/*}
  local -a cand=("$repo" "$run_dir" /tmp) extra=() canon=()
  [[ -z ${TMPDIR:-} ]] || cand+=("$TMPDIR")
  [[ -z ${ROAM_VM_SHARE:-} ]] || IFS=: read -r -a extra <<< "$ROAM_VM_SHARE"
  mapfile -t canon < <(realpath -e -q -- "${cand[@]}" "${extra[@]}" || true)
  shares=()
  for p in "${canon[@]}"; do
    [[ -d $p && $p != / ]] || continue
    keep=1
    for q in "${canon[@]}"; do
      # Drop p if another entry holds it (or equals it and came first).
      if [[ $p == "$q"/* ]]; then keep=0; break; fi
    done
    for q in "${shares[@]}"; do
      [[ $p == "$q" ]] && keep=0
    done
    ((keep)) && shares+=("$p")
  done
  return 0
}

# run.sh: the environment that matters, the directory, the command; every string quoted.
write_run_sh() {
  local name
  local -a extra=()
  read -r -a extra <<< "${ROAM_VM_PASSENV:-}"
  {
    echo "# written by vcan-run.sh; run by /bin/sh in the VM"
    while IFS= read -r name; do
      case $name in
        PATH | HOME | USER | LOGNAME | LANG | LANGUAGE | LC_* | TZ | TERM | TMPDIR | ROAM_* | \
          ASAN_OPTIONS | UBSAN_OPTIONS | LSAN_OPTIONS | TSAN_OPTIONS | MSAN_OPTIONS) ;;
        *) [[ " ${extra[*]} " == *" $name "* ]] || continue ;;
      esac
      [[ $name =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || continue
      if [[ $name == PATH ]]; then shq "$caller_path"; else shq "${!name}"; fi
      echo "export $name=$REPLY"
    done < <(compgen -e)
    local dir msg err a
    shq "$run_dir"; dir=$REPLY
    shq "cannot enter $run_dir in the VM"; msg=$REPLY
    shq "$scratch/error"; err=$REPLY
    echo "cd $dir || { echo $msg > $err; exit 125; }"
    printf 'exec'
    for a in "$@"; do
      shq "$a"
      printf ' %s' "$REPLY"
    done
    echo
  } > "$scratch/run.sh"
}

run_vm() {
  need qemu-system-x86_64 qemu-system-x86
  need flock util-linux
  need timeout coreutils
  need ip iproute2
  mkdir -p "$cache" || die "cannot create the cache $cache"
  local lock_fd
  exec {lock_fd}>> "$cache/.lock" || die "cannot write to the cache $cache"
  # One run prepares the cache; parallel runs wait for it.
  flock -w 900 "$lock_fd" || die "the cache $cache stayed locked for 15 minutes"
  select_kernel
  prepare_initramfs
  exec {lock_fd}>&-

  trap cleanup EXIT
  trap 'on_signal 2' INT
  trap 'on_signal 15' TERM
  trap 'on_signal 1' HUP
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/roam-vcan.XXXXXX") || die "cannot create a scratch directory in ${TMPDIR:-/tmp}"

  local -a shares=()
  writable_shares
  write_run_sh "$@"
  {
    # Host programs by absolute path: busybox would run its own applets for bare names.
    local var tool
    for var in IP:ip TIMEOUT_BIN:timeout; do
      tool=$(type -P "${var#*:}")
      shq "$tool"
      echo "ROAM_VM_${var%%:*}=$REPLY"
    done
    shq "${ifaces[*]}"
    echo "ROAM_VM_IFACES=$REPLY"
    echo "ROAM_VM_TIMEOUT=$timeout_s"
    shq "$scratch"
    echo "ROAM_VM_SCRATCH=$REPLY"
    echo "ROAM_VM_NSHARES=${#shares[@]}"
    local i
    for i in "${!shares[@]}"; do
      shq "${shares[$i]}"
      echo "ROAM_VM_SHARE_$i=$REPLY"
    done
  } > "$scratch/vm.conf"

  local mem=${ROAM_VM_MEM:-1024} smp=${ROAM_VM_SMP:-1} boot_timeout=${ROAM_VM_BOOT_TIMEOUT:-120}
  [[ $mem =~ ^[0-9]+$ && $smp =~ ^[0-9]+$ && $boot_timeout =~ ^[0-9]+$ ]] ||
    die "ROAM_VM_MEM, ROAM_VM_SMP and ROAM_VM_BOOT_TIMEOUT want whole numbers"
  # The kernel alone takes 66 MB; below this it resets without a word.
  ((mem >= 256)) || die "ROAM_VM_MEM=$mem: the VM needs at least 256 MiB"
  # (In qemu option values a comma is written as two.)
  local -a q=(qemu-system-x86_64 -machine "pc,accel=tcg" -m "$mem" -smp "$smp"
    -nodefaults -no-user-config -display none -no-reboot
    -kernel "$kernel_image" -initrd "$initrd" -append "$KERNEL_CMDLINE"
    -chardev "file,id=con,path=${scratch//,/,,}/console.log" -serial chardev:con
    -fsdev "local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap"
    -device "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot"
    -fsdev "local,id=scratch,path=${scratch//,/,,},security_model=none,multidevs=remap"
    -device "virtio-9p-pci,fsdev=scratch,mount_tag=scratch"
    -device virtio-serial-pci
    -chardev "file,id=out,path=${scratch//,/,,}/out" -device "virtserialport,chardev=out,name=roam.stdout"
    -chardev "file,id=err,path=${scratch//,/,,}/err" -device "virtserialport,chardev=err,name=roam.stderr")
  # qboot is a smaller firmware than SeaBIOS: starts faster.
  [[ -r /usr/share/qemu/qboot.rom ]] && q+=(-bios /usr/share/qemu/qboot.rom)
  for i in "${!shares[@]}"; do
    q+=(-fsdev "local,id=rw$i,path=${shares[$i]//,/,,},security_model=none,multidevs=remap"
      -device "virtio-9p-pci,fsdev=rw$i,mount_tag=rw$i")
  done
  note "writable in the VM: ${shares[*]}"

  # CMD's output: virtio ports -> FIFOs -> cat -> our stdout and stderr, whatever they are
  # (pipe, file, terminal, socket). qemu's stdin is /dev/null: it never touches a terminal.
  mkfifo "$scratch/out" "$scratch/err"
  cat "$scratch/out" & relay_pids+=($!)
  cat "$scratch/err" >&2 & relay_pids+=($!)

  local t0=$EPOCHREALTIME qrc=0
  timeout --kill-after=5 $((timeout_s + boot_timeout)) "${q[@]}" \
    < /dev/null > "$scratch/qemu.log" 2>&1 &
  qemu_pid=$!
  wait "$qemu_pid" || qrc=$?
  qemu_pid=
  local t1=$EPOCHREALTIME
  # If qemu never opened a FIFO, its cat still waits in open(): a writer that leaves at once
  # ends it.
  local fd f
  for f in "$scratch/out" "$scratch/err"; do
    exec {fd}<> "$f"
    exec {fd}>&-
  done
  wait "${relay_pids[@]}" 2> /dev/null || true
  relay_pids=()

  if [[ ${ROAM_VM_VERBOSE:-0} == 1 ]]; then
    cat "$scratch/console.log" "$scratch/qemu.log" >&2 2> /dev/null || true
    local started=-
    [[ -r $scratch/started ]] && started=$(cut -d' ' -f1 "$scratch/started")
    note "guest uptime when CMD started: $started s; total $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b-a}') s (qemu exit $qrc)"
  fi

  local rc
  if [[ -s $scratch/error ]]; then
    die "VM: $(< "$scratch/error")"
  elif [[ -s $scratch/status ]]; then
    read -r rc < "$scratch/status"
    [[ $rc =~ ^[0-9]+$ ]] || die "VM reported a bad status '$rc'"
    ((rc == 0)) || console_surprises
    exit "$rc"
  fi
  vm_failure_details
  if [[ -e $scratch/started ]]; then
    ((qrc == 124 || qrc == 137)) &&
      { echo "roam: vcan-run: the command did not finish in ${timeout_s} s and the VM had to be killed" >&2; exit 124; }
    die "the VM stopped while the command ran, without a status (qemu exit $qrc; kernel panic or out of memory? ROAM_VM_MEM)"
  fi
  ((qrc == 124 || qrc == 137)) && die "the VM did not start the command within $boot_timeout s (ROAM_VM_VERBOSE=1 shows the boot)"
  [[ -s $scratch/console.log ]] ||
    die "the VM stopped before its kernel printed a line (qemu exit $qrc; kernel $kernel_image; ROAM_VM_VERBOSE=1 shows more)"
  die "the VM did not start the command (qemu exit $qrc; kernel $kernel_image; ROAM_VM_VERBOSE=1 shows the boot)"
}

# For a command that failed: what the console holds beyond the usual (kernel errors such as
# an oops, init's complaints), which may be why.
console_surprises() {
  [[ ${ROAM_VM_VERBOSE:-0} == 1 ]] && return 0
  local lines
  lines=$(grep -Ev '^roam-vm: [0-9.]+ s: |^\[ *[0-9.]+\] reboot: Restarting system' "$scratch/console.log" 2> /dev/null |
    tail -n 30 || true)
  [[ -z $lines ]] || printf 'roam: vcan-run: the VM console says:\n%s\n' "$lines" >&2
  return 0
}

# What qemu and the console said, for a VM that failed.
vm_failure_details() {
  [[ ${ROAM_VM_VERBOSE:-0} == 1 ]] && return 0
  if [[ -s $scratch/qemu.log ]]; then
    echo "roam: vcan-run: qemu said:" >&2
    tail -n 20 "$scratch/qemu.log" >&2
  fi
  if [[ -s $scratch/console.log ]]; then
    echo "roam: vcan-run: end of the VM console:" >&2
    tail -n 30 "$scratch/console.log" >&2
  fi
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
    run_vm "$@"
    ;;
  vm) run_vm "$@" ;;
esac
