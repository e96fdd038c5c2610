#!/usr/bin/env bash
# What every tests/cli/*_tests.sh shares: its arguments, a work folder, the checks and helpers.
# Usage: source "$(dirname "$0")/cli_support.sh" as a script's first command; then CASE is
# $case_name, RGBT_RIG $rig, SHARED_DATA $data, and $work is removed on exit.
set -uo pipefail
case_name=$1
rig=$2
data=$3
checkout=$(cd "$(dirname "$0")/../.." && pwd)  # the project's tree: config/, scripts/
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
need_data() { [ -d "$data/$1" ] || { echo "SKIPPED: shared data $1 is not in this checkout"; exit 77; }; }
expect_in() { grep -qF -- "$1" "$2" || { cat "$2" >&2; fail "expected \"$1\" in $2"; }; }

# The bytes of a session's first N frames: both images and each text file's first N lines.
frames_sum() {
  local k
  for k in $(seq 1 "$2"); do
    cat "$1/visible/$(printf %05dv.png "$k")" "$1/infrared/$(printf %05di.png "$k")"
  done | sha256sum
  for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
    head -n "$2" "$1/$f" | sha256sum
  done
}
# Every file of a folder and its bytes, the writers' lock aside.
tree_sum() { (cd "$1" && find . -type f ! -name .capture.lock | sort | xargs -r sha256sum); }
# `capture` on the virtual clock at 320x240: what most capture and session cases start from.
capture_sim() { "$rig" capture --virtual-clock --width 320 --height 240 "$@"; }
# Starts "$rig" with these arguments in the background, a console at any free port among them,
# and sets pid, url and token_file from its console line; the exit trap stops it.
start_with_console() {
  "$rig" "$@" >"$work/out.txt" 2>"$work/err.txt" &
  pid=$!
  for _ in $(seq 100); do grep -q "^console: " "$work/out.txt" && break; sleep 0.1; done
  line=$(grep "^console: " "$work/out.txt") || { kill "$pid"; fail "no console line"; }
  url=$(sed -E 's/^console: ([^ ]+) .*/\1/' <<<"$line")
  token_file=$(sed -E 's/.*\(token: (.*)\)$/\1/' <<<"$line")
  trap 'kill "$pid" 2>/dev/null; rm -rf "$work" "$token_file"' EXIT
}
