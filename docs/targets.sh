#!/usr/bin/env bash
# Regenerates docs/targets.dot and docs/targets.svg, the graph of roam's library and program
# targets, from the real CMake targets (cmake --graphviz); tests, benchmarks, fuzz targets and
# helper interface targets are left out. Needs graphviz (dot) for the SVG.
#   docs/targets.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/CMakeGraphVizOptions.cmake" <<'OPTIONS'
set(GRAPHVIZ_GRAPH_NAME "roam targets")
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_CUSTOM_TARGETS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS "^roam-.*tests?$" "^roam-.*-test-main$" "^roam-bench$" "^roam-fuzz"
    "^roam-export-equivalence" "^roam-target-check$" "^roam-hil" "^roam-port-tests$"
    "^roam_warnings$" "^roam_example_scenes$"
    "^doctest" "^benchmark" "^Threads" "^freestanding" "^roam-unit" "^roam-core-tests$"
    "^roam-no-heap" "^make_mat_seeds$" "^roam-fixed-integer-only$" "^roam-freestanding-check$"
    "^roam-port-freestanding$" "^roam-port-no-heap$")
OPTIONS
cmake -S . -B "$tmp" -DCMAKE_BUILD_TYPE=Release --graphviz="$tmp/targets.dot" > /dev/null
# Node ids are numbered in the order cmake met them; the file is kept as cmake wrote it.
cp "$tmp/targets.dot" docs/targets.dot
if command -v dot > /dev/null; then
  dot -Tsvg docs/targets.dot -o docs/targets.svg
fi
echo "docs/targets.sh: wrote docs/targets.dot$(command -v dot > /dev/null && echo ' and docs/targets.svg')"
