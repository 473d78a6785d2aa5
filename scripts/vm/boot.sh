# shellcheck shell=bash disable=SC2154  # the variables named below come from the caller
# scripts/vm/boot.sh — a VM run for scripts/vcan-run.sh: boots the kernel and initramfs in
# qemu (software emulation, no KVM), with the host's file system shared read-only at the same
# paths and the writable directories over it, runs the command there through scripts/vm/init.sh,
# relays its stdout and stderr, and exits with its status (124 on its time-out, 125 when the
# VM could not run it, with the reason). What the VM sees and passes on is in the header of
# scripts/vcan-run.sh (the manual); how the guest side works is in the header of init.sh.
#
# A sourced file, not a program: run_vm takes over the harness (it never returns; traps and
# exit status are the harness's own, and CMD's output goes straight to the harness's stdout and
# stderr); scripts/vcan-run.sh sources it after scripts/vm/common.sh, fetch-kernel.sh and
# build-initramfs.sh, once the arguments are parsed and the VM is chosen.
#
#   run_vm CMD [ARGS...]   reads ifaces, timeout_s, run_dir, caller_path, script_dir (the front
#                          end's), ROAM_VM_MEM, ROAM_VM_SMP, ROAM_VM_BOOT_TIMEOUT, ROAM_VM_SHARE,
#                          ROAM_VM_PASSENV, ROAM_VM_VERBOSE, ROAM_VM_KEEP; prepares the kernel
#                          (select_kernel) and the initramfs (prepare_initramfs) under the cache's
#                          lock, then boots.
[[ ${BASH_SOURCE[0]} != "$0" ]] || { echo "roam: $0: a part of scripts/vcan-run.sh, to be sourced by it" >&2; exit 125; }

# Fixed: nothing from the caller goes on the kernel command line. Under emulation on a busy host
# the TSC and local APIC timer calibrate badly (time ran 15 times too fast once): the clock is the
# HPET, which follows the host's time. ACPI stays (the HPET is found through it), but not for PCI
# interrupt routing, which costs 1 s of AML interpretation. No crypto self-tests (0.3 s), no
# read-only kernel data and its W+X check (0.2 s; a throwaway VM), less probing.
# console=ttyS0 is a log file on the host.
readonly KERNEL_CMDLINE="console=ttyS0 quiet panic=-1 clocksource=hpet pci=noacpi cryptomgr.notests \
rodata=off mitigations=off no_timer_check i8042.noaux i8042.nokbd i8042.nopnp 8250.nr_uarts=1"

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
