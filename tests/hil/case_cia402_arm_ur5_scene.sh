#!/usr/bin/env bash
# HIL (CiA 402): case_arm_scene.sh with the 6-axis UR5 in 3D on CiA 402 drives (nodes 1-6, master node 100).
CASE=cia402_arm_ur5_scene ARM=ur5 PROTOCOL=cia402 exec "$(dirname "$0")/case_arm_scene.sh" "$@"
