#!/usr/bin/env bash
# Builds the fuzz targets with clang, libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer
# in build/fuzz, then runs each for a bounded time from its seed corpus (docs/robustness.md).
# Fails on any crash, leak or sanitizer report, and leaves the input that caused it in
# build/fuzz/findings/TARGET/.
#
#   scripts/fuzz.sh [--seconds N] [TARGET…]     (default 30 s each, every target)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=30
if [ "${1:-}" = "--seconds" ]; then
  seconds=$2
  shift 2
fi
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(rig_config calibration_file raw_container box_rows session_folder v4l2_negotiation)
fi

build=build/fuzz
sanitizers="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# The tree's warning set is GCC's (some of its flags clang does not know): warnings are the
# ordinary build's job, so here they are not errors.
# -O1, as libFuzzer's documentation builds, and line tables only: stack traces still name file
# and line, and CI waits less for the build than with -O2 -g.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++ -DRGBT_FUZZ=ON -DRGBT_WARNINGS_AS_ERRORS=OFF \
  -DRGBT_COUNT_ALLOCATIONS=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link $sanitizers -Wno-unknown-warning-option" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" >/dev/null
cmake --build "$build" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One target on each core at a time: each still has its own `seconds` of a core.
fuzz_one() {
  local target=$1
  local corpus="$build/corpus/$target"  # what this run adds; the seeds stay as they are
  local findings="$build/findings/$target"
  mkdir -p "$corpus" "$findings"
  local seeds=("tests/fuzz/corpus/$target")
  [ -d "tests/fuzz/crashes/$target" ] && seeds+=("tests/fuzz/crashes/$target")
  if ! "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" "${seeds[@]}" \
    >"$build/$target.log" 2>&1; then
    echo "fuzz: $target FAILED: $(ls "$findings")" >&2
    grep -m 5 -E "ERROR|runtime error|SUMMARY" "$build/$target.log" >&2 || true
    return 1
  fi
  echo "fuzz: $target, ${seconds}s: $(grep -E "^stat::number_of_executed_units" "$build/$target.log" |
    tail -1)"
}

status=0
running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$(nproc)" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
  fuzz_one "$target" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
