#!/usr/bin/env bash
# scripts/configure.sh PRESET [CMAKE_ARG...]: cmake --preset PRESET (release, sanitize, fuzz), with
# the build tree's cache started afresh when another generator made it: the presets use Ninja,
# and a tree an older checkout configured with make would stop cmake ("does not match the
# generator used previously"). The other scripts configure through this.
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:?usage: scripts/configure.sh PRESET [CMAKE_ARG...]}
shift
case $preset in
  release) dir=build ;;
  sanitize) dir=build-sanitize ;;
  fuzz) dir=build-fuzz ;;
  *) echo "roam: configure.sh: unknown preset '$preset' (release, sanitize, fuzz)" >&2; exit 2 ;;
esac
fresh=()
if [ -f "$dir/CMakeCache.txt" ] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$dir/CMakeCache.txt"; then
  echo "roam: $dir/ was configured with another generator: configuring it afresh for Ninja" >&2
  fresh=(--fresh)
fi
exec cmake --preset "$preset" "${fresh[@]}" "$@"
