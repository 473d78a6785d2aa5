#!/usr/bin/env bash
# Installs the Debian packages roam needs, only those missing. Source it or run it as root.
#   scripts/deps.sh            build + test dependencies
# Every dependency comes from Debian 12's archive; nothing is downloaded from elsewhere.
set -euo pipefail

ROAM_PACKAGES=(
  # build
  cmake g++ make pkg-config
  # core
  libeigen3-dev
  # host tools: scene/model files, CLI, plots; learning (K-Means, SVR) and LASA .mat files
  nlohmann-json3-dev libcli11-dev libcairo2-dev libopencv-core-dev libsvm-dev libmatio-dev zlib1g-dev
  # tests and benchmarks
  doctest-dev libbenchmark-dev
)

missing=()
for p in "${ROAM_PACKAGES[@]}"; do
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
