#!/usr/bin/env bash
# End-to-end checks of `session repair` and what reads a torn session; exit 77 means skipped.
# Usage: session_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: session-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  session-interrupted)
    # A power loss took the last 3 lines of five files, the frame in flight left an image and a
    # temporary, a write was cut short: 57 frames are complete.
    capture_sim --out "$work/d/s" --seconds 2 >/dev/null 2>&1 || fail "capture exited $?"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt infrared.txt tracker.txt; do
      head -n 57 "$work/d/s/$f" >"$work/cut" && cat "$work/cut" >"$work/d/s/$f"
    done
    printf '12.3' >>"$work/d/s/turntable.txt"
    printf '31,40,2' >>"$work/d/s/infrared.txt"  # a box row cut short: no reader may read it
    cp "$work/d/s/visible/00001v.png" "$work/d/s/visible/.partial-00061v.png"
    before=$(tree_sum "$work/d/s")
    kept=$(frames_sum "$work/d/s" 57)
    "$rig" replay "$work/d/s" --out "$work/r" >"$work/out.txt" 2>"$work/err.txt" ||
      fail "replay exited $?"
    expect_in "replayed $work/d/s (57 frames" "$work/out.txt"
    expect_in "replay takes its 57 complete frames and leaves out a torn line of turntable.txt, 3 lines of visible.txt, a torn line of infrared.txt, visible/00058v.png" "$work/err.txt"
    [ "$(wc -l <"$work/r/boxes.txt")" -eq 57 ] || fail "replay did not track the 57 frames"
    "$rig" track --tracker csrt-rgbt --sequence "$work/d/s" --out "$work/res/s.txt" \
      >"$work/out.txt" 2>"$work/err.txt" || fail "track exited $?"
    expect_in '"frames":57' "$work/out.txt"
    expect_in "track takes its 57 complete frames" "$work/err.txt"
    "$rig" eval --dataset "$work/d" --results "$work/res" >"$work/out.txt" 2>"$work/err.txt" ||
      { cat "$work/err.txt" >&2; fail "eval exited $?"; }
    expect_in "eval takes its 57 complete frames" "$work/err.txt"
    expect_in "1 sequences in $work/d" "$work/out.txt"
    capture_sim --out "$work/d/s" --append --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "appended to an interrupted session"
    expect_in "interrupted: a torn line of turntable.txt, 3 lines of visible.txt, a torn line of infrared.txt" "$work/err.txt"
    expect_in "\`rgbt-rig session repair $work/d/s\` removes them; nothing was written" "$work/err.txt"
    [ "$(tree_sum "$work/d/s")" = "$before" ] || fail "a reader or the refused append wrote"
    "$rig" session repair "$work/d/s" >"$work/out.txt" || fail "repair exited $?"
    expect_in "kept 57 complete frames; removed a torn line of turntable.txt, 3 lines of visible.txt, a torn line of infrared.txt" "$work/out.txt"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/d/s/$f")" -eq 57 ] && [ -z "$(tail -c 1 "$work/d/s/$f")" ] ||
        fail "$f is not 57 whole lines"
    done
    [ "$(ls -A "$work/d/s/visible" | grep -c png)" -eq 57 ] || fail "images past frame 57 kept"
    [ "$(frames_sum "$work/d/s" 57)" = "$kept" ] || fail "the repair changed kept frames"
    "$rig" session repair "$work/d/s" >"$work/out.txt" || fail "second repair exited $?"
    expect_in "57 complete frames, nothing to repair" "$work/out.txt"
    capture_sim --out "$work/d/s" --append --cycles 3 >/dev/null 2>&1 || fail "append exited $?"
    [ -f "$work/d/s/visible/00060v.png" ] && [ "$(wc -l <"$work/d/s/turntable.txt")" -eq 60 ] ||
      fail "the append did not number on from 57"
    ;;
  session-repair-refuses)
    # What a crash cannot leave is refused, the session untouched: CRLF, a lost timestamps file.
    capture_sim --out "$work/s" --seconds 1 >/dev/null 2>&1 || fail "capture exited $?"
    cp "$work/s/visible/00030v.png" "$work/s/visible/00031v.png"
    sed -i 's/$/\r/' "$work/s/visible.txt" "$work/s/infrared.txt"
    before=$(tree_sum "$work/s")
    "$rig" session repair "$work/s" 2>"$work/err.txt" && fail "repaired CRLF text"
    expect_in "$work/s/visible.txt:1: CRLF line ending" "$work/err.txt"
    [ "$(tree_sum "$work/s")" = "$before" ] || fail "the refused repair changed the session"
    capture_sim --out "$work/s" --append --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "appended to CRLF text"
    [ "$(tree_sum "$work/s")" = "$before" ] || fail "the refused append changed the session"
    sed -i 's/\r$//' "$work/s/visible.txt" "$work/s/infrared.txt"
    mv "$work/s/infrared/timestamps.txt" "$work/stamps"
    before=$(tree_sum "$work/s")
    "$rig" session repair "$work/s" 2>"$work/err.txt" && fail "repaired without timestamps"
    expect_in "$work/s/infrared/timestamps.txt: missing" "$work/err.txt"
    [ "$(tree_sum "$work/s")" = "$before" ] || fail "the refused repair changed the session"
    "$rig" replay "$work/s" >/dev/null 2>"$work/err.txt" && fail "replayed without timestamps"
    expect_in "$work/s/infrared/timestamps.txt: missing" "$work/err.txt"
    mv "$work/stamps" "$work/s/infrared/timestamps.txt"
    cp "$work/s/turntable.txt" "$work/angles"
    sed -i '3s/.*/a word/' "$work/s/turntable.txt"
    "$rig" replay "$work/s" >/dev/null 2>"$work/err.txt" && fail "replayed words for angles"
    expect_in "$work/s/turntable.txt:3: \"a word\" is not what a capture writes (degrees)" "$work/err.txt"
    mv "$work/angles" "$work/s/turntable.txt"
    "$rig" session repair "$work/s" >"$work/out.txt" || fail "repair exited $?"
    expect_in "kept 30 complete frames; removed visible/00031v.png" "$work/out.txt"
    "$rig" make-sequence --out "$work/seq" --frames 5 >/dev/null || fail "make-sequence"
    "$rig" session repair "$work/seq" 2>"$work/err.txt" && fail "repaired a non-session"
    expect_in "not a capture session of rgbt-rig" "$work/err.txt"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
