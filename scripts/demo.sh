#!/usr/bin/env bash
# The main job: build roam, evaluate ROAM on a shipped example scene, and write the field as
# CSV and a PNG of streamlines, obstacles and attractor into out/.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh
cmake --preset release > /dev/null
cmake --build --preset release

mkdir -p out
scene=examples/scenes/ellipse_box_2d.json
build/bin/roam field --scene "$scene" --grid -4,6,-5,4,41,37 --out out/field.csv
build/bin/roam plot --scene "$scene" --out out/field.png
build/bin/roam plot --scene examples/scenes/boundary_2d.json --out out/boundary.png
echo "roam demo: wrote out/field.csv, out/field.png and out/boundary.png"
