#!/usr/bin/env bash
# HIL (CiA 402): case_tx_refusal.sh on CiA 402 drives (nodes 2, 3).
CASE=cia402_tx_refusal PROTOCOL=cia402 exec "$(dirname "$0")/case_tx_refusal.sh" "$@"
