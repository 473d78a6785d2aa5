#!/usr/bin/env bash
# HIL: case_teach_repeat.sh with CiA 402 drives (nodes 1-3, master node 100).
CASE=cia402_teach_repeat PROTOCOL=cia402 exec "$(dirname "$0")/case_teach_repeat.sh" "$@"
