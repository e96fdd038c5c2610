#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig track` as a user runs it; exit 77 means skipped.
# Usage: track_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: track-*
source "$(dirname "$0")/cli_support.sh" || exit 1

# Three generated sequences in one dataset folder.
make_dataset() {
  for seed in 1 2 3; do
    "$rig" make-sequence --out "$work/dataset/synthetic-$seed" --frames 30 --seed "$seed" >/dev/null ||
      fail "make-sequence"
  done
}

case "$case_name" in
  track-sequence)
    "$rig" make-sequence --out "$work/seq" --frames 40 >/dev/null || fail "make-sequence"
    "$rig" track --tracker csrt-rgbt --sequence "$work/seq" --out "$work/boxes.txt" \
      --json "$work/run.json" >"$work/out.txt" || fail "track exited $?"
    [ "$(wc -l <"$work/boxes.txt")" -eq 40 ] || fail "expected 40 boxes"
    for key in '"tracker":"csrt-rgbt"' '"sequence":"seq"' '"frames":40' '"fps":' '"mean_ms":' \
      '"p99_ms":' '"mpr":' '"msr":'; do
      expect_in "$key" "$work/run.json"
    done
    ;;
  track-sgt-weights)
    # One modality-weight pair per frame in the JSON file (a single-band sequence's absent band
    # weighs 0) and one patch-weight map per frame; a tracker without weights is refused.
    "$rig" make-sequence --out "$work/seq" --frames 12 >/dev/null || fail "make-sequence"
    "$rig" track --tracker sgt --sequence "$work/seq" --json "$work/run.json" \
      --weights "$work/maps" >"$work/out.txt" || fail "track exited $?"
    python3 - "$work/run.json" <<'PY' || fail "modality_weights"
import json, sys
w = json.load(open(sys.argv[1]))["modality_weights"]
assert len(w) == 12 and all(len(p) == 2 for p in w), w
assert w[0] == [1, 1] and all(0 < v <= 1 for p in w for v in p), w
PY
    [ "$(find "$work/maps" -name '*w.png' | wc -l)" -eq 12 ] || fail "expected 12 weight maps"
    [ -s "$work/maps/00012w.png" ] || fail "empty weight map"
    ! grep -q modality_weights "$work/out.txt" || fail "per-frame weights flood stdout"
    rm -rf "$work/seq/infrared" "$work/seq/infrared.txt"
    "$rig" track --tracker sgt --sequence "$work/seq" --json "$work/ccd.json" >/dev/null ||
      fail "visible-only track exited $?"
    python3 - "$work/ccd.json" <<'PY' || fail "visible-only modality_weights"
import json, sys
w = json.load(open(sys.argv[1]))["modality_weights"]
assert all(p[1] == 0 and p[0] > 0 for p in w), w
PY
    "$rig" track --tracker csrt --sequence "$work/seq" --weights "$work/none" 2>"$work/err.txt" &&
      fail "csrt wrote weight maps"
    expect_in "learns no patch weights" "$work/err.txt"
    ;;
  track-unknown-tracker)
    "$rig" track --tracker nosuch --sequence "$work" 2>"$work/err.txt" && fail "accepted"
    expect_in "nosuch" "$work/err.txt"
    ;;
  track-dataset-shards-and-resume)
    make_dataset
    "$rig" track --tracker kcf --dataset "$work/dataset" --results "$work/results" --shard 1/2 \
      --jobs 2 2>"$work/err1.txt" || fail "shard 1/2 exited $?"
    [ -f "$work/results/synthetic-1.txt" ] && [ -f "$work/results/synthetic-3.txt" ] ||
      fail "shard 1/2 should track sequences 1 and 3"
    [ ! -e "$work/results/synthetic-2.txt" ] || fail "shard 1/2 tracked sequence 2"
    "$rig" track --tracker kcf --dataset "$work/dataset" --results "$work/results" --resume \
      2>"$work/err2.txt" || fail "resume exited $?"
    expect_in "on 1 of 3 sequences" "$work/err2.txt"
    "$rig" eval --dataset "$work/dataset" --results "kcf=$work/results" >"$work/out.txt" ||
      fail "eval exited $?"
    expect_in "kcf                      3       90" "$work/out.txt"
    ;;
  track-reset-protocol)
    make_dataset
    "$rig" track --tracker kcf-t --dataset "$work/dataset" --results "$work/reset" \
      --protocol reset 2>/dev/null || fail "track exited $?"
    head -1 "$work/reset/synthetic-1.txt" | grep -qx 1 || fail "a trajectory starts with 1"
    "$rig" eval --dataset "$work/dataset" --results "$work/reset" --json "$work/s.json" \
      >"$work/out.txt" || fail "eval exited $?"
    expect_in '"accuracy":' "$work/s.json"
    expect_in '"eao":' "$work/s.json"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
