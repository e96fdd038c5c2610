#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig eval` as a user runs it; exit 77 means skipped.
# Usage: eval_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: eval-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  eval-rgbt234)
    need_data rgbt234
    "$rig" eval --dataset "$data/rgbt234" --results "$data/rgbt234/results/ADRNet" \
      --json "$work/scores.json" --plots "$work/plots" >"$work/out.txt" || fail "eval exited $?"
    expect_in "0.8067  0.5695" "$work/out.txt"
    expect_in '"protocol":"rgbt234"' "$work/scores.json"
    expect_in '"frames":116649' "$work/scores.json"
    expect_in '"afterrain":{"mpr":1,"msr":0.737127' "$work/scores.json"
    [ "$(ls "$work/plots" | wc -l)" -eq 26 ] || fail "expected 26 plots, got $(ls "$work/plots")"
    ;;
  eval-named-trackers-ranked)
    need_data gtot
    "$rig" eval --dataset "$data/gtot" --results "Second=$data/gtot/results/CAT" \
      --results "First=$data/gtot/results/MANet++" >"$work/out.txt" || fail "eval exited $?"
    expect_in "1   First" "$work/out.txt"
    expect_in "2   Second" "$work/out.txt"
    ;;
  eval-bad-row)
    need_data gtot
    cp -r "$data/gtot/results/CAT" "$work/CAT" && chmod -R u+w "$work/CAT"
    sed -i '7s/.*/209.0 155.0 oops/' "$work/CAT/CAT_BlackCar.txt"
    "$rig" eval --dataset "$data/gtot" --results "$work/CAT" 2>"$work/err.txt" && fail "a bad row was accepted"
    expect_in "CAT_BlackCar.txt:7: unparseable row" "$work/err.txt"
    ;;
  eval-missing-dataset)
    "$rig" eval --dataset "$work/nowhere" --results "$work" 2>"$work/err.txt" && fail "accepted"
    expect_in "$work/nowhere: dataset folder not found" "$work/err.txt"
    ;;
  eval-ambiguous-input)
    need_data gtot
    cp -r "$data/gtot/results/CAT" "$work/CAT" && chmod -R u+w "$work/CAT"
    cp "$work/CAT/CAT_BlackCar.txt" "$work/CAT/BlackCar.txt"
    "$rig" eval --dataset "$data/gtot" --results "$work/CAT" 2>"$work/err.txt" && fail "picked one of two results"
    expect_in "both BlackCar.txt and CAT_BlackCar.txt could be the result for BlackCar" "$work/err.txt"
    rm "$work/CAT/BlackCar.txt"
    printf 'BlackCar\nBlackSwan1\nBlackCar\n' >"$work/list.txt"
    "$rig" eval --dataset "$data/gtot" --sequences "$work/list.txt" --results "$work/CAT" \
      2>"$work/err.txt" && fail "scored a sequence twice"
    expect_in "list.txt:3: sequence BlackCar listed twice (first on line 1)" "$work/err.txt"
    sed -i '7s/.*/1e309 155.0 100 63/' "$work/CAT/CAT_BlackCar.txt"
    "$rig" eval --dataset "$data/gtot" --results "$work/CAT" 2>"$work/err.txt" && fail "took 1e309"
    expect_in "CAT_BlackCar.txt:7: row \"1e309 155.0 100 63\": 1e309 is not a finite number" "$work/err.txt"
    ;;
  eval-long-term-set)
    need_data sequences
    need_data tno
    RGBT_RIG="$rig" RGBT_DATA="$data" "$(dirname "$0")/../../scripts/long-term-set.sh" "$work/lt" \
      >"$work/out.txt" 2>&1 || { cat "$work/out.txt" >&2; fail "the set's script exited"; }
    # bird2 covered on frames 40-69: the truth absent there, the target there before and after.
    [ "$(sed -n '40,69p' "$work/lt/ccd/otb_bird2-occlusion/init.txt" | sort -u)" = "0,0,0,0" ] ||
      fail "bird2's covered frames are not all absent"
    sed -n '39p;70p' "$work/lt/ccd/otb_bird2-occlusion/init.txt" | grep -q '^0,0,0,0$' &&
      fail "bird2's frames beside the cover are absent"
    expect_in "long-term, over confidence thresholds" "$work/out.txt"
    expect_in '"long_term":' "$work/lt/rgbt.json"
    [ -s "$work/lt/results/thermal/sgt/confidence/tir_crowd-exit.txt" ] || fail "no confidences"
    "$rig" cut-sequence --sequence "$work/lt/ccd/otb_bird2-occlusion" \
      --out "$work/lt/ccd/otb_bird2-occlusion" --cut exit --from 10 --frames 5 2>"$work/err.txt" &&
      fail "cut a sequence over itself"
    expect_in "otb_bird2-occlusion: not empty" "$work/err.txt"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
