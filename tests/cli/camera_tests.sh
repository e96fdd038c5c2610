#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig cameras` and `camera-test`; exit 77 means skipped.
# Usage: camera_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: cameras-*, camera-test-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  cameras-none)
    ls /dev/video* >/dev/null 2>&1 && { echo "SKIPPED: this machine has /dev/video* devices"; exit 77; }
    "$rig" cameras 2>"$work/err.txt" && fail "cameras succeeded with no device"
    expect_in "no V4L2 capture device on this machine" "$work/err.txt"
    "$rig" camera-test --device /dev/video-absent --seconds 1 2>"$work/err.txt" && fail "accepted"
    expect_in "/dev/video-absent: cannot open" "$work/err.txt"
    ;;
  camera-test-fake)
    "$rig" camera-test --device fake --seconds 1 --fps 30 >"$work/out.txt" || fail "exited $?"
    expect_in "fake: 640x480 YUYV @ 30 fps" "$work/out.txt"
    expect_in "dropped 0" "$work/out.txt"
    expect_in "interval mean 33.3" "$work/out.txt"
    ;;
  camera-test-recording)
    "$rig" make-sequence --out "$work/seq" --frames 20 >/dev/null || fail "make-sequence"
    "$rig" convert "$work/seq/visible" "$work/v.rgbtraw" --fps 50 >/dev/null || fail "convert"
    "$rig" camera-test --device "$work/v.rgbtraw" --seconds 10 --faults drop_every=4 \
      >"$work/out.txt" || fail "camera-test exited $?"
    expect_in "320x240 BGR3 @ 50 fps" "$work/out.txt"
    expect_in "frames 15 in 0." "$work/out.txt"  # the recording's end, not the 10 s asked
    expect_in "dropped 5" "$work/out.txt"
    "$rig" camera-test --device "$work/v.rgbtraw" --faults stall=3 2>"$work/err.txt" &&
      fail "took an unknown fault"
    expect_in 'unknown fault "stall"' "$work/err.txt"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
