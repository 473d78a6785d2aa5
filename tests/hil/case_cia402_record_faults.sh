#!/usr/bin/env bash
# HIL (CiA 402): case_record_faults.sh on CiA 402 drives (nodes 2, 3).
CASE=cia402_record_faults PROTOCOL=cia402 exec "$(dirname "$0")/case_record_faults.sh" "$@"
