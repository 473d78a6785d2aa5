# shellcheck shell=bash
# scripts/vm/fetch-kernel.sh — the VM's kernel, for scripts/vcan-run.sh: Debian's own kernel
# package (the one linux-image-amd64 points to, as -unsigned), downloaded once with
# `apt-get download` (never installed) into the cache, of which only what the VM boots is kept:
# the kernel proper (decompressed out of the bzImage where the kernel has a PVH entry point,
# else the bzImage itself) and the modules below with their dependencies.
#
# A sourced file, not a program: select_kernel hands its results to the caller in variables
# and ends the whole harness with status 125 (die) when it cannot; scripts/vcan-run.sh sources
# it for a VM run, with scripts/vm/common.sh (die, need) already sourced and sbin on PATH.
#
# Sets on sourcing: BOOT_MODULES, ONDEMAND_MODULES, cache (ROAM_VM_CACHE or
# ${XDG_CACHE_HOME:-$HOME/.cache}/roam/vm). The caller holds the cache's lock around
# select_kernel (parallel runs share the cache).
#   select_kernel   sets kdir (the cached kernel's directory), kver, kernel_image: a cached
#                   kernel (of ROAM_VM_KERNEL_PKG, if set) when there is one, with no apt at all;
#                   else it finds the package and fetches it (fetch_kernel) first.
[[ ${BASH_SOURCE[0]} != "$0" ]] || { echo "roam: $0: a part of scripts/vcan-run.sh, to be sourced by it" >&2; exit 125; }

# Loaded at boot by init.sh (keep the lists in step); on-demand ones are only packed.
readonly BOOT_MODULES=(virtio_pci virtio_console 9pnet_virtio 9p can can_raw can_dev vcan)
readonly ONDEMAND_MODULES=(can_bcm can_gw can_isotp can_j1939 vxcan)

cache=${ROAM_VM_CACHE:-${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/roam/vm}
kdir=
kernel_image=
kver=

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
