#!/usr/bin/env bash
# The whole test suite, through ctest: the release build (unit, property, reference, no-heap,
# host-tool and CLI tests) and the same tests built with AddressSanitizer + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh all

echo "== release build"
cmake --preset release > /dev/null
cmake --build --preset release
ctest --preset release

echo "== ASan + UBSan build"
cmake --preset sanitize > /dev/null
cmake --build --preset sanitize
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp ctest --preset sanitize

echo "== fuzz regression (clang libFuzzer, every target over its committed corpus)"
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz
ctest --preset fuzz
