#!/bin/sh
# /init of the vcan VM: PID 1 in the initramfs that scripts/vm/build-initramfs.sh builds (busybox ash).
#
# It loads the modules, mounts the host's file system (read-only 9p share "hostroot") at
# /newroot with the writable shares over it at their host paths, creates the CAN interfaces,
# runs the command chrooted into that view and resets the VM. The host speaks to it only through
# the scratch share (tag "scratch"), never through the kernel command line:
#   vm.conf   read here: ROAM_VM_IFACES, ROAM_VM_TIMEOUT, ROAM_VM_SCRATCH (the scratch dir's
#             host path), ROAM_VM_NSHARES and ROAM_VM_SHARE_<i> (host path of share tag rw<i>),
#             ROAM_VM_IP, ROAM_VM_TIMEOUT_BIN (the host's ip and timeout: absolute paths, since
#             this busybox runs its own applets for bare names)
#   run.sh    run by the host's /bin/sh in the chroot: exports the environment, cd, exec CMD
#   started   written when CMD starts (guest uptime); status: CMD's exit status;
#   error     why the VM could not run CMD (the host then exits 125 with this message)
# CMD's stdout and stderr reach the virtio serial ports named roam.stdout and roam.stderr
# (through FIFOs and cat); this script's own messages and the kernel's go to the console (ttyS0,
# a log file on the host). Whatever CMD leaves running is killed when it exits.
# Protocol modules that are not loaded here (can-bcm, can-gw, can-isotp, can-j1939, vxcan) are
# in the initramfs and load on demand: the kernel runs /sbin/modprobe (busybox) in this root.

export PATH=/usr/sbin:/usr/bin:/sbin:/bin

say() { echo "roam-vm: $*" > /dev/console; }

# Progress with the guest uptime, on the console (shown by ROAM_VM_VERBOSE=1): where boot time goes.
mark() {
  read -r up _ < /proc/uptime
  say "$up s: $*"
}

# Reports why CMD could not run, then stops the VM: the host turns this into exit 125.
fail() {
  say "$*"
  if [ -d /scratch/. ] && [ ! -e /scratch/error ]; then
    echo "$*" > /scratch/error
  fi
  halt_vm
}

halt_vm() {
  # 9p writes go straight to the host (cache=mmap); sync flushes what mmap left dirty.
  sync
  # A reset ends qemu (-no-reboot), with or without ACPI; a power-off without ACPI would hang.
  reboot -f
}

uptime_s() { read -r up _ < /proc/uptime; echo "${up%%.*}"; }

mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
# devtmpfs has no /dev/fd and friends; shells and <(...) need them. /newroot/dev is the same
# devtmpfs, so they appear there too.
ln -sf /proc/self/fd /dev/fd
ln -sf /proc/self/fd/0 /dev/stdin
ln -sf /proc/self/fd/1 /dev/stdout
ln -sf /proc/self/fd/2 /dev/stderr
hostname roam-vm
mark "init"

# virtio transport and 9p first (the shares), then SocketCAN: can, can-raw, can-dev, vcan.
MODULES="virtio_pci virtio_console 9pnet_virtio 9p can can_raw can_dev vcan"
# shellcheck disable=SC2086  # a list of names
modprobe -a $MODULES || fail "cannot load the kernel modules ($MODULES)"

mark "modules loaded"
P9_RW="trans=virtio,version=9p2000.L,msize=512000,cache=mmap"
mkdir -p /scratch
mount -t 9p -o "$P9_RW" scratch /scratch || fail "cannot mount the scratch share"
[ -r /scratch/vm.conf ] || fail "no vm.conf in the scratch share"
# shellcheck source=/dev/null  # written by scripts/vm/boot.sh
. /scratch/vm.conf

# The host's root, read-only; page cache on (loose): nothing changes under it during a run.
mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=loose,ro hostroot /newroot \
  || fail "cannot mount the host root share"

i=0
while [ "$i" -lt "${ROAM_VM_NSHARES:-0}" ]; do
  share=
  eval "share=\$ROAM_VM_SHARE_$i"
  [ -d "/newroot$share" ] || fail "writable share $share: no such directory in the host root"
  mount -t 9p -o "$P9_RW" "rw$i" "/newroot$share" || fail "cannot mount writable share $share"
  i=$((i + 1))
done

mount -t proc proc /newroot/proc || fail "cannot mount /proc"
mount -t sysfs sysfs /newroot/sys || fail "cannot mount /sys"
mount -t devtmpfs devtmpfs /newroot/dev || fail "cannot mount /dev"
mkdir -p /dev/pts /dev/shm
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts /newroot/dev/pts || fail "cannot mount /dev/pts"
mount -t tmpfs -o mode=1777 tmpfs /newroot/dev/shm || fail "cannot mount /dev/shm"
# /run holds the host's sockets and pid files, which mean nothing here: an empty tmpfs.
if [ -d /newroot/run ]; then
  mount -t tmpfs -o mode=755 tmpfs /newroot/run || fail "cannot mount /run"
fi
# /tmp is normally a writable share; if not, give the command an empty one.
if ! grep -q " /newroot/tmp " /proc/mounts; then
  mount -t tmpfs -o mode=1777 tmpfs /newroot/tmp || fail "cannot mount /tmp"
fi
# The scratch dir at its host path too: run.sh lives there.
mount -o bind /scratch "/newroot$ROAM_VM_SCRATCH" || fail "cannot bind the scratch dir"

mark "shares mounted"
# The interfaces, with the host's iproute2 (busybox ip cannot create links). One batch: each
# program started through 9p costs time under emulation.
{
  echo "link set dev lo up"
  for ifc in $ROAM_VM_IFACES; do
    echo "link add dev $ifc type vcan"
    echo "link set dev $ifc up"
  done
} > /scratch/ip.batch
chroot /newroot "$ROAM_VM_IP" -batch "$ROAM_VM_SCRATCH/ip.batch" > /dev/console 2>&1 \
  || fail "cannot create the CAN interfaces ($ROAM_VM_IFACES)"

# The output ports, found by name (their numbering depends on the device order). qemu adds
# them by control messages after the driver loaded: wait for them.
out=
err=
tries=0
while [ -z "$out" ] || [ -z "$err" ]; do
  for p in /sys/class/virtio-ports/*; do
    [ -r "$p/name" ] || continue
    case "$(cat "$p/name")" in
      roam.stdout) out=/dev/${p##*/} ;;
      roam.stderr) err=/dev/${p##*/} ;;
    esac
  done
  tries=$((tries + 1))
  [ "$tries" -le 100 ] || fail "no virtio serial ports for stdout and stderr"
  if [ -z "$out" ] || [ -z "$err" ]; then sleep 0.05; fi
done

# Runs CMD; fds 3 and 4 are the ports. A port can be open only once at a time, so CMD writes
# into FIFOs and cat relays them: CMD may reopen /dev/stdout or /dev/stderr. When CMD is done,
# what it left running in its process group (timeout makes one) is killed, so that the relays
# see the end of their input and everything CMD wrote reaches the host before the reset.
run_cmd() {
  mkfifo /cmd.out /cmd.err || return 125
  cat /cmd.out >&3 &
  relay_out=$!
  cat /cmd.err >&4 &
  relay_err=$!
  mark "interfaces up, starting the command"
  t0=$(uptime_s)
  cat /proc/uptime > /scratch/started
  # coreutils timeout from the host: 124 on timeout; TERM first, KILL 10 s later. An empty
  # environment (busybox env, no program to load through 9p): run.sh sets the host's.
  env -i chroot /newroot "$ROAM_VM_TIMEOUT_BIN" --kill-after=10 "$ROAM_VM_TIMEOUT" \
    /bin/sh "$ROAM_VM_SCRATCH/run.sh" \
    < /dev/null > /cmd.out 2> /cmd.err 3>&- 4>&- &
  cmd=$!
  # (stderr: the shell's "Killed" note for a command ended by a signal is noise.)
  wait "$cmd" 2> /dev/null
  rc=$?
  kill -s KILL -- "-$cmd" 2> /dev/null
  # Killed after ignoring TERM: still a timeout, not a crash.
  if [ "$rc" -eq 137 ] && [ $(($(uptime_s) - t0)) -ge "$ROAM_VM_TIMEOUT" ]; then
    rc=124
  fi
  # A daemon CMD started in a session of its own may hold the FIFOs: give up on it after 3 s.
  (sleep 3 && kill "$relay_out" "$relay_err") 2> /dev/null &
  watchdog=$!
  wait "$relay_out" "$relay_err"
  kill "$watchdog" 2> /dev/null
  return "$rc"
}

rc=0
run_cmd 3> "$out" 4> "$err" || rc=$?
[ -e /scratch/started ] || fail "cannot open the output ports $out, $err"
echo "$rc" > /scratch/status.tmp && mv /scratch/status.tmp /scratch/status
mark "command exited with status $rc"
halt_vm
