#!/usr/bin/env bash
# Regenerates docs/dsopt_cshape_top.png, the README's 3D figure: a model learned from the
# odd-numbered demonstrations of ds-opt's 3D_Cshape_top (KUKA arm, metres), drawn by
# `roam plot` as three orthographic views with all demonstrations and the rollouts from their
# starts; and prints the README's ds-opt table source (roam learn-bench on the whole folder).
# The dataset is read from $ROAM_DSOPT_DIR, else ../shared/datasets/ds-opt; it is not part of
# the repository. Needs a built roam (cmake --preset release && cmake --build build).
#   docs/dsopt_figure.sh
set -euo pipefail
cd "$(dirname "$0")/.."
data=${ROAM_DSOPT_DIR:-../shared/datasets/ds-opt}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
build/bin/roam learn --mat "$data/3D_Cshape_top.mat" --demos 1,3,5,7,9,11 --out "$tmp/cshape_top.json"
build/bin/roam plot --model "$tmp/cshape_top.json" --mat "$data/3D_Cshape_top.mat" \
  --width 1500 --height 560 --out docs/dsopt_cshape_top.png
build/bin/roam learn-bench --data "$data" --out "$tmp/learn_bench.csv"
