#!/usr/bin/env bash
# The main job: build roam; learn a LASA shape from its demonstrations (model file, picture of
# the learned field with the regions and demonstrations, a rollout); avoid an obstacle placed
# on the learned path; and evaluate ROAM on a shipped example scene (CSV + picture). All into
# out/. The LASA dataset is read from $ROAM_LASA_DIR or ../shared/datasets/lasa.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh
cmake --preset release > /dev/null
cmake --build --preset release

lasa=${ROAM_LASA_DIR:-../shared/datasets/lasa}
if [ ! -f "$lasa/Angle.mat" ]; then
  echo "roam demo: no LASA dataset at $lasa; set ROAM_LASA_DIR (scripts/fetch-lasa.sh DIR fetches it)" >&2
  exit 1
fi
roam=build/bin/roam
mkdir -p out

# 1. Motion learning: demonstrations 1-4 of the Angle shape.
$roam learn --lasa "$lasa/Angle.mat" --demos 1,2,3,4 --subsample 2 --out out/angle_model.json
$roam plot --model out/angle_model.json --lasa "$lasa/Angle.mat" --out out/angle_learned.png
$roam rollout --model out/angle_model.json --from -40,0 --dt 0.01 --steps 3000 --out out/angle_rollout.csv
# ... with an obstacle on the learned path: ROAM with the learned field as initial dynamics.
$roam plot --model out/angle_model.json --scene examples/scenes/angle_obstacle.json \
  --lasa "$lasa/Angle.mat" --out out/angle_obstacle.png
$roam export --model out/angle_model.json --scalar float --name angle --out out/angle.hpp

# 2. Obstacle avoidance on an example scene.
scene=examples/scenes/ellipse_box_2d.json
$roam field --scene "$scene" --grid -4,6,-5,4,41,37 --out out/field.csv
$roam plot --scene "$scene" --out out/field.png
$roam plot --scene examples/scenes/boundary_2d.json --out out/boundary.png
echo "roam demo: wrote out/angle_model.json, out/angle_learned.png, out/angle_rollout.csv," \
     "out/angle_obstacle.png, out/angle.hpp, out/field.csv, out/field.png and out/boundary.png"
