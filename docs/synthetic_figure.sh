#!/usr/bin/env bash
# Regenerates docs/synthetic_outward.png and docs/synthetic_spiral.png, the README's figures of
# the motions away from the attractor and the spirals: synthetic demonstrations written by
# `roam synth-demos` (seed 1), learned with the automatic cluster count at full rate, drawn by
# `roam plot` with the demonstrations and the rollouts from their starts; then prints the
# README's table source (`roam synth-bench`). Needs a built roam (cmake --preset release &&
# cmake --build build).
#   docs/synthetic_figure.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for shape in outward spiral; do
  build/bin/roam synth-demos --shape "$shape" --out "$tmp/$shape.csv"
  build/bin/roam learn --csv "$tmp/$shape.csv" --subsample 1 --out "$tmp/$shape.json"
  build/bin/roam plot --model "$tmp/$shape.json" --csv "$tmp/$shape.csv" --width 700 --height 560 \
    --out "docs/synthetic_$shape.png"
done
build/bin/roam synth-bench --out "$tmp/synth_bench.csv"
