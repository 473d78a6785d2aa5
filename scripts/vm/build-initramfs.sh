# shellcheck shell=bash disable=SC2154  # the variables named below come from the caller
# scripts/vm/build-initramfs.sh — the VM's initramfs, for scripts/vcan-run.sh: static busybox,
# scripts/vm/init.sh as /init and the modules of the kernel that scripts/vm/fetch-kernel.sh
# selected, as an uncompressed cpio in the cache, rebuilt only when one of its inputs changes.
#
# A sourced file, not a program: prepare_initramfs hands its result to the caller in a variable
# and ends the whole harness with status 125 (die) when it cannot; scripts/vcan-run.sh sources
# it for a VM run, after scripts/vm/common.sh (die, note, need) and scripts/vm/fetch-kernel.sh.
#
#   prepare_initramfs   sets initrd (the image's path). Reads script_dir (scripts/), cache,
#                       kdir, kver, BOOT_MODULES, ONDEMAND_MODULES (select_kernel has run). The
#                       caller holds the cache's lock. Images of other inputs that have not been
#                       used for an hour are deleted.
[[ ${BASH_SOURCE[0]} != "$0" ]] || { echo "roam: $0: a part of scripts/vcan-run.sh, to be sourced by it" >&2; exit 125; }

initrd=

# Sets initrd: busybox, init.sh and the modules as an uncompressed cpio (decompressing costs
# more under emulation than loading 3 MB), rebuilt when its inputs' hash changes.
prepare_initramfs() {
  local bb hash st
  bb=$(command -v busybox) || die "busybox not found (install busybox-static)"
  [[ -r $script_dir/vm/init.sh ]] || die "$script_dir/vm/init.sh is missing"
  # The inputs (this file builds it too) by identity: size, time, inode; cheaper than content.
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
