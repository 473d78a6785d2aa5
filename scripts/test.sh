#!/usr/bin/env bash
# The whole test suite, through ctest, in three tiers:
#   release   unit, property, reference, no-heap, host-tool, CLI, export, install, port and Python
#             (pytest, label python) tests,
#             the Cortex-M images in QEMU (label target) and SocketCAN on vcan (label hil, in a
#             VM where the kernel has no CAN)
#   sanitize  the host and HIL tests again, built with AddressSanitizer + UBSan (+ LeakSanitizer)
#             (not the Python module: an instrumented extension needs a preloaded ASan runtime)
#   fuzz      every libFuzzer target over its committed corpus (clang)
# It installs what it needs first (scripts/deps.sh all).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh all

echo "== release build"
scripts/configure.sh release > /dev/null
cmake --build --preset release
ctest --preset release

echo "== ASan + UBSan build"
scripts/configure.sh sanitize > /dev/null
cmake --build --preset sanitize
ctest --preset sanitize   # the sanitizers' options are in the preset

echo "== fuzz regression (clang libFuzzer, every target over its committed corpus)"
scripts/configure.sh fuzz > /dev/null
cmake --build --preset fuzz
ctest --preset fuzz
