#!/usr/bin/env bash
# HIL (CiA 402): case_record_robot.sh on CiA 402 drives (nodes 1, 2, 3; the master on node 10).
CASE=cia402_record_robot PROTOCOL=cia402 exec "$(dirname "$0")/case_record_robot.sh" "$@"
