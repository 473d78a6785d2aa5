#!/usr/bin/env bash
# Installs the Debian packages roam needs, only those missing. Run it as root.
#   scripts/deps.sh                 build the library, the roam command, the Python module, their
#                                   tests and benchmarks
#   scripts/deps.sh target hil fuzz ...and the test tiers that need more: the Cortex-M cross
#                                   toolchain and QEMU (target), the vcan VM (hil), clang's
#                                   libFuzzer (fuzz); `all` is every group
# Every dependency comes from Debian 12's archive; nothing is downloaded from elsewhere.
set -euo pipefail

ROAM_PACKAGES=(
  # build
  cmake ninja-build g++ make pkg-config
  # core
  libeigen3-dev
  # host tools: scene/model files, CLI, plots; learning (K-Means, SVR) and LASA .mat files
  nlohmann-json3-dev libcli11-dev libcairo2-dev libopencv-core-dev libsvm-dev libmatio-dev zlib1g-dev
  # tests and benchmarks
  doctest-dev libbenchmark-dev
  # the Python module (import roam: pybind11 on Debian's python3, numpy), its tests (pytest,
  # matplotlib for roam.plot) and its install test (a venv; pip with setuptools and wheel)
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-venv
  python3-pip python3-setuptools python3-wheel
)
# Cortex-M firmware: the cross toolchain with newlib, and QEMU's mps2 boards to run it.
TARGET_PACKAGES=(gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libnewlib-dev
                 libstdc++-arm-none-eabi-newlib libstdc++-arm-none-eabi-dev qemu-system-arm)
# SocketCAN tests: can-utils and iproute2, and what boots Debian's kernel (which has vcan) in a VM
# where the running kernel has no CAN (the kernel package itself is fetched by scripts/vcan-run.sh).
HIL_PACKAGES=(can-utils iproute2 qemu-system-x86 busybox-static cpio kmod)
# Fuzzing: clang 14 with libFuzzer and its sanitizer runtimes.
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

wanted=("${ROAM_PACKAGES[@]}")
for group in "$@"; do
  case "$group" in
    target) wanted+=("${TARGET_PACKAGES[@]}") ;;
    hil) wanted+=("${HIL_PACKAGES[@]}") ;;
    fuzz) wanted+=("${FUZZ_PACKAGES[@]}") ;;
    all) wanted+=("${TARGET_PACKAGES[@]}" "${HIL_PACKAGES[@]}" "${FUZZ_PACKAGES[@]}") ;;
    *) echo "roam: deps.sh: unknown group '$group' (target, hil, fuzz, all)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "roam: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "roam: run as root (or install them yourself): apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
