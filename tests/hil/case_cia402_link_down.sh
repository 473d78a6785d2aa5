#!/usr/bin/env bash
# HIL (CiA 402): case_link_down.sh on CiA 402 drives (nodes 2, 3).
CASE=cia402_link_down PROTOCOL=cia402 exec "$(dirname "$0")/case_link_down.sh" "$@"
