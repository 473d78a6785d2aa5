#!/usr/bin/env bash
# Long fuzzing runs of the libFuzzer targets in tests/fuzz/ (the ctest `fuzz` tier only replays
# the committed corpora plus a few thousand fixed-seed mutations).
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS] [JOBS]
#     TARGET   scene_json, model_json, export_roundtrip, lasa_mat, csv, core_eval, fixed_point,
#              odrive_frames, canopen_frames, sdo_client (the port's CAN input: codecs, drive
#              adapters, SDO client), or all (the default); a name from `ls tests/fuzz/*.cpp`
#     SECONDS  time per target (-max_total_time), default 300
#     JOBS     targets run side by side, default 1 (the machine's cores are shared: keep it ≤ 2)
#
# Builds the `fuzz` preset (clang 14, ASan + UBSan + libFuzzer; scripts/deps.sh fuzz installs
# it), then fuzzes each target from its committed corpus. New inputs go to
# build-fuzz/fuzz-corpus/<target>/ (scratch, kept between runs, so runs continue where the
# last one stopped), crashes, leaks and timeouts to build-fuzz/artifacts/<target>/, the log to
# build-fuzz/fuzz-logs/<target>.log. At the end it prints, per target, the executions, the
# corpus size, and any artifacts.
#
# A finding: reproduce with `build-fuzz/bin/fuzz_<target> ARTIFACT`, fix it, copy the artifact
# into tests/fuzz/corpus/<target>/ (named after what it found) so the regression tier keeps
# it. To fold the scratch corpus into the committed one, minimized:
#   build-fuzz/bin/fuzz_<target> -merge=1 tests/fuzz/corpus/<target> build-fuzz/fuzz-corpus/<target>
# (keep the committed corpora small: a few hundred kB in all).
set -euo pipefail
cd "$(dirname "$0")/.."

target=${1:-all}
seconds=${2:-300}
jobs=${3:-1}

all_targets=()
for f in tests/fuzz/*.cpp; do
  name=$(basename "$f" .cpp)
  [ "$name" = make_mat_seeds ] && continue
  all_targets+=("$name")
done
if [ "$target" = all ]; then
  targets=("${all_targets[@]}")
elif [ -f "tests/fuzz/$target.cpp" ] && [ "$target" != make_mat_seeds ]; then
  targets=("$target")
else
  echo "roam: fuzz.sh: unknown target '$target' (${all_targets[*]} or all)" >&2
  exit 2
fi

scripts/deps.sh fuzz
scripts/configure.sh fuzz > /dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build --preset fuzz --target "${build_targets[@]}"

dict_of() {
  case "$1" in
    scene_json | model_json | export_roundtrip) echo tests/fuzz/json.dict ;;
    lasa_mat) echo tests/fuzz/mat.dict ;;
    csv) echo tests/fuzz/csv.dict ;;
    # odrive_frames, canopen_frames, sdo_client: binary operation streams, no dictionary
    *) echo "" ;;
  esac
}

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p build-fuzz/fuzz-logs

run_one() {
  local t=$1
  local scratch=build-fuzz/fuzz-corpus/$t artifacts=build-fuzz/artifacts/$t
  local log=build-fuzz/fuzz-logs/$t.log dict
  dict=$(dict_of "$t")
  mkdir -p "$scratch" "$artifacts"
  local args=(-max_total_time="$seconds" -timeout=30 -print_final_stats=1
              -artifact_prefix="$artifacts/")
  [ -n "$dict" ] && args+=(-dict="$dict")
  echo "== fuzz_$t for ${seconds}s (log: $log)"
  # A finding ends the run with a non-zero exit; the summary below reports it.
  build-fuzz/bin/fuzz_"$t" "${args[@]}" "$scratch" "tests/fuzz/corpus/$t" > "$log" 2>&1 || true
}

running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

echo
printf '%-18s %12s %14s %10s  %s\n' target executions 'corpus (files)' 'kB' findings
status=0
for t in "${targets[@]}"; do
  log=build-fuzz/fuzz-logs/$t.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  files=$(find "build-fuzz/fuzz-corpus/$t" "tests/fuzz/corpus/$t" -type f | wc -l)
  kb=$(du -sk "build-fuzz/fuzz-corpus/$t" | cut -f1)
  findings=$(find "build-fuzz/artifacts/$t" -type f | wc -l)
  summary=""
  if [ "$findings" -gt 0 ]; then
    summary="$findings in build-fuzz/artifacts/$t/"
    status=1
  fi
  if grep -q "ERROR: libFuzzer\|ERROR: AddressSanitizer\|runtime error:\|fuzz property violated" "$log"; then
    summary="${summary:-see $log}: $(grep -m1 -o "fuzz property violated.*\|ERROR: [A-Za-z]*: [a-z -]*\|runtime error:.*" "$log" | head -c 120)"
    status=1
  fi
  printf '%-18s %12s %14s %10s  %s\n' "$t" "${execs:-?}" "$files" "$kb" "${summary:-none}"
done
exit $status
