#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig annotate --export` as a user runs it; exit 77 means skipped.
# Usage: annotate_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: annotate-*
source "$(dirname "$0")/cli_support.sh" || exit 1

# A box file's rows as numbers, whatever their notation.
numbers() { awk -F, '{ printf "%.9g %.9g %.9g %.9g\n", $1, $2, $3, $4 }' "$1"; }

case "$case_name" in
  annotate-export)
    capture_sim --out "$work/s" --seconds 2 >/dev/null 2>&1 || fail "capture exited $?"
    # The session scored where it lies, as a dataset of one sequence, against a tracker's run.
    mkdir "$work/direct" && ln -s "$work/s" "$work/direct/s"
    "$rig" track --tracker csrt --dataset "$work/direct" --results "$work/run" 2>/dev/null ||
      fail "track on the session exited $?"
    "$rig" eval --dataset "$work/direct" --results "$work/run" --json "$work/direct.json" \
      >/dev/null || fail "eval on the session exited $?"
    for layout in rgbt234 gtot lasher; do
      "$rig" annotate "$work/s" --export "$work/$layout" --layout "$layout" --attribute CM \
        >"$work/out.txt" || fail "annotate --export --layout $layout exited $?"
      expect_in "exported 1 sequence of $work/s to $work/$layout ($layout layout)" "$work/out.txt"
      expect_in "stage: first, by the tracker during capture, not reviewed" \
        "$work/$layout/gt/s/annotation.yaml"
      expect_in "annotator: " "$work/$layout/gt/s/annotation.yaml"
      expect_in "last_frame: 60" "$work/$layout/gt/s/annotation.yaml"
      [ "$(cat "$work/$layout/attributes/CM.txt")" = 1 ] || fail "$layout: CM not ticked"
      [ "$(cat "$work/$layout/attributes/FM.txt")" = 0 ] || fail "$layout: FM ticked"
      # track --dataset and eval take the export as it is; eval scores the session's run on it.
      "$rig" track --tracker csrt --dataset "$work/$layout" --results "$work/run-$layout" \
        2>/dev/null || fail "track --dataset on the $layout export exited $?"
      [ -s "$work/run-$layout/s.txt" ] || fail "track wrote no boxes for the $layout export"
      "$rig" eval --dataset "$work/$layout" --results "$work/run" \
        --json "$work/$layout.json" >/dev/null || fail "eval on the $layout export exited $?"
    done
    # RGBT234: the same numbers (written shortest: 120.00 as 120), images and scores.
    for band in visible infrared; do
      cmp <(numbers "$work/s/$band.txt") <(numbers "$work/rgbt234/gt/s/$band.txt") ||
        fail "$band.txt holds other boxes"
    done
    cmp "$work/s/infrared/00060i.png" "$work/rgbt234/gt/s/infrared/00060i.png" || fail "image"
    cmp "$work/run/s.txt" "$work/run-rgbt234/s.txt" || fail "track ran otherwise on the export"
    /usr/bin/python3 - "$work/direct.json" "$work/rgbt234.json" <<'PY' || fail "scores differ"
import json, sys
direct, exported = (json.load(open(f)) for f in sys.argv[1:])
# Every figure, the per-attribute ones aside: the session has no attribute files to score by.
for a, b in zip(direct["trackers"], exported["trackers"], strict=True):
    a.pop("attributes"), b.pop("attributes")
    assert a == b, (a, b)
PY
    # GTOT: corners x1 y1 x2 y2 of the same boxes; LasHeR: one box a frame, the CCD's.
    IFS=, read -r x y w h <"$work/s/visible.txt"
    IFS=, read -r x1 y1 x2 y2 <"$work/gtot/gt/s/groundTruth_v.txt"
    awk -v a="$x,$y,$w,$h" -v b="$x1,$y1,$x2,$y2" 'function off(d) { return d < 0 ? -d : d }
      BEGIN { split(a, p, ","); split(b, q, ",");
        exit !(p[1] == q[1] && p[2] == q[2] && off(p[1] + p[3] - q[3]) < 1e-9 && off(p[2] + p[4] - q[4]) < 1e-9) }' ||
      fail "GTOT corners $x1,$y1,$x2,$y2 are not the box $x,$y,$w,$h"
    [ -d "$work/gtot/gt/s/v" ] && [ -d "$work/gtot/gt/s/i" ] || fail "GTOT image folders"
    cmp <(numbers "$work/s/visible.txt") <(numbers "$work/lasher/gt/s/init.txt") ||
      fail "LasHeR init.txt holds other boxes"
    expect_in "s" "$work/lasher/test_sequences.txt"
    # A cut: frames 11..30 renumbered from 1, their boxes, named after the range.
    "$rig" annotate "$work/s" --export "$work/cut" --cut 11-30 >/dev/null || fail "cut exited $?"
    cmp <(numbers "$work/s/visible.txt" | sed -n 11,30p) <(numbers "$work/cut/gt/s-11-30/visible.txt") ||
      fail "cut boxes"
    cmp "$work/s/visible/00011v.png" "$work/cut/gt/s-11-30/visible/00001v.png" || fail "cut images"
    expect_in "first_frame: 11" "$work/cut/gt/s-11-30/annotation.yaml"
    # LI from the CCD's pictures: a generated sequence darkens over its middle third.
    "$rig" make-sequence --out "$work/dark" --frames 60 >/dev/null || fail "make-sequence"
    "$rig" annotate "$work/dark" --export "$work/lit" --cut 1-15 --cut 1-60 >/dev/null ||
      fail "annotate --export of a generated sequence exited $?"
    li=$(sed -n 's/^suggested_attributes: {.*LI: \([0-9]*\).*/\1/p' "$work/lit/gt/dark-1-60/annotation.yaml")
    [ -n "$li" ] && [ "$li" -gt 20 ] && [ "$li" -le 40 ] || fail "LI suggested at \"$li\", not in the dark third"
    ! grep -q "LI:" "$work/lit/gt/dark-1-15/annotation.yaml" || fail "LI suggested before the dark"
    # Bad input is refused, naming the field, and nothing is written.
    for bad in "--cut 40-10|cut last frame 10 is before its first frame 40" \
               "--cut 1-61|cut last frame 61 is outside ($work/s has frames 1..60)" \
               "--cut 0-5|cut first frame 0 is outside" "--cut 5|cut \"5\": expected FIRST-LAST" \
               "--attribute XX|attribute \"XX\" is none of the paper's: NO PO HO LI LR TC DEF FM SV MB CM BC" \
               "--layout vot|--layout: vot not in {rgbt234,gtot,lasher}"; do
      # shellcheck disable=SC2086
      "$rig" annotate "$work/s" --export "$work/bad" ${bad%%|*} 2>"$work/err.txt" &&
        fail "annotate took ${bad%%|*}"
      expect_in "${bad#*|}" "$work/err.txt"
      [ -e "$work/bad" ] && fail "a refused export (${bad%%|*}) wrote $work/bad"
    done
    "$rig" annotate "$work/s" --export "$work/rgbt234" 2>"$work/err.txt" && fail "overwrote"
    expect_in "$work/rgbt234: exists; an export writes a new folder" "$work/err.txt"
    ls -a "$work" | grep -q partial && fail "a refused export left its partial folder"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
