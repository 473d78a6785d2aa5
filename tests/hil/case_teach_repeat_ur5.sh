#!/usr/bin/env bash
# HIL: case_teach_repeat.sh with the UR5 in 3D with synthetic 3D demonstrations.
CASE=teach_repeat_ur5 ARM=ur5 exec "$(dirname "$0")/case_teach_repeat.sh" "$@"
