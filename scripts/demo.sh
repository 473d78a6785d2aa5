#!/usr/bin/env bash
# The main job: build the roam command; learn a LASA shape from its demonstrations (model file,
# picture of the learned field with the regions and demonstrations, a rollout); avoid an
# obstacle placed on the learned path; and evaluate ROAM on a shipped example scene (CSV +
# picture). All into out/. The LASA dataset is read from $ROAM_LASA_DIR or
# ../shared/datasets/lasa; without it, the demonstrations shipped with
# examples/learned_model/ (demos.csv, an arch) stand in, and every output is still written.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh
scripts/configure.sh release --log-level=ERROR > /dev/null  # the dataset is reported below, once
cmake --build --preset release --target roam  # only the command: no tests, benchmarks, firmware

lasa=${ROAM_LASA_DIR:-../shared/datasets/lasa}
roam=build/bin/roam
mkdir -p out

if [ -f "$lasa/Angle.mat" ]; then
  # 1. Motion learning: demonstrations 1-4 of the Angle shape.
  shape=angle
  demos=(--lasa "$lasa/Angle.mat")
  $roam learn "${demos[@]}" --demos 1,2,3,4 --subsample 2 --out out/angle_model.json
  obstacles=examples/scenes/angle_obstacle.json
else
  echo "roam demo: no LASA dataset at $lasa (set ROAM_LASA_DIR; scripts/fetch-lasa.sh DIR" \
       "fetches it): learning from the shipped examples/learned_model/demos.csv instead" >&2
  # 1. Motion learning: the four arch demonstrations shipped with the example project.
  shape=arch
  demos=(--csv examples/learned_model/demos.csv)
  $roam learn "${demos[@]}" --seed 1 --out out/arch_model.json
  obstacles=examples/scenes/arch_obstacle.json
fi
model=out/${shape}_model.json
$roam plot --model "$model" "${demos[@]}" --out "out/${shape}_learned.png"
$roam rollout --model "$model" --from -40,0 --dt 0.01 --steps 3000 --out "out/${shape}_rollout.csv"
# ... with an obstacle on the learned path: ROAM with the learned field as initial dynamics.
$roam plot --model "$model" --scene "$obstacles" "${demos[@]}" --out "out/${shape}_obstacle.png"
$roam export --model "$model" --scalar float --name "$shape" --out "out/${shape}.hpp"

# 2. Obstacle avoidance on an example scene.
scene=examples/scenes/ellipse_box_2d.json
$roam field --scene "$scene" --grid -4,6,-5,4,41,37 --out out/field.csv
$roam plot --scene "$scene" --out out/field.png
$roam plot --scene examples/scenes/boundary_2d.json --out out/boundary.png
echo "roam demo: wrote out/${shape}_model.json, out/${shape}_learned.png," \
     "out/${shape}_rollout.csv, out/${shape}_obstacle.png, out/${shape}.hpp, out/field.csv," \
     "out/field.png and out/boundary.png"
