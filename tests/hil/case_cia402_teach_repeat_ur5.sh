#!/usr/bin/env bash
# HIL: case_teach_repeat.sh with the UR5 in 3D on CiA 402 drives (nodes 1-6, master node 100).
CASE=cia402_teach_repeat_ur5 ARM=ur5 PROTOCOL=cia402 exec "$(dirname "$0")/case_teach_repeat.sh" "$@"
