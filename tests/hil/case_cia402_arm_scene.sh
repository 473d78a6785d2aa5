#!/usr/bin/env bash
# HIL (CiA 402): case_arm_scene.sh on CiA 402 drives (nodes 1-3, master node 100).
CASE=cia402_arm_scene PROTOCOL=cia402 exec "$(dirname "$0")/case_arm_scene.sh" "$@"
