#!/usr/bin/env bash
# HIL: case_arm_scene.sh with the 6-axis UR5 in 3D (nodes 1-6).
CASE=arm_ur5_scene ARM=ur5 exec "$(dirname "$0")/case_arm_scene.sh" "$@"
