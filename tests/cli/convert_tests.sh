#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig convert` as a user runs it; exit 77 means skipped.
# Usage: convert_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: convert-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  convert-round-trip)
    "$rig" make-sequence --out "$work/seq" --frames 20 >/dev/null || fail "make-sequence"
    seq 1000000 33333333 634333327 >"$work/seq/infrared/timestamps.txt"
    for band in visible infrared; do
      "$rig" convert "$work/seq/$band" "$work/$band.rgbtraw" --fps 30 >"$work/out.txt" ||
        fail "convert to a container exited $?"
      "$rig" convert "$work/$band.rgbtraw" "$work/back/$band" >>"$work/out.txt" ||
        fail "convert to images exited $?"
      "$rig" convert "$work/back/$band" "$work/again-$band.rgbtraw" --fps 30 >>"$work/out.txt" ||
        fail "convert back exited $?"
      cmp "$work/$band.rgbtraw" "$work/again-$band.rgbtraw" || fail "$band did not round-trip"
    done
    expect_in "20 frames 320x240 GREY, with timestamps" "$work/out.txt"
    [ -f "$work/back/infrared/00020i.png" ] || fail "images not named in the RGBT234 way"
    cmp "$work/seq/infrared/timestamps.txt" "$work/back/infrared/timestamps.txt" ||
      fail "timestamps did not round-trip"
    ;;
  convert-bad-input)
    "$rig" make-sequence --out "$work/seq" --frames 5 >/dev/null || fail "make-sequence"
    "$rig" convert "$work/seq/visible" "$work/v.rgbtraw" >/dev/null || fail "convert exited $?"
    "$rig" convert "$work/seq/visible" "$work/v.rgbtraw" 2>"$work/err.txt" && fail "overwrote"
    expect_in "v.rgbtraw: already exists" "$work/err.txt"
    head -c 500000 "$work/v.rgbtraw" >"$work/cut.rgbtraw"
    "$rig" convert "$work/cut.rgbtraw" "$work/out" 2>"$work/err.txt" && fail "took a cut file"
    expect_in "cut.rgbtraw: truncated: frame 3 of 5 is cut short" "$work/err.txt"
    [ ! -e "$work/out" ] || fail "a failed conversion left its output"
    printf 'GIF89a-not-a-container-at-all-but-long-enough-for-a-header-of-64-bytes' >"$work/g.raw"
    "$rig" convert "$work/g.raw" "$work/out" 2>"$work/err.txt" && fail "took a foreign file"
    expect_in "g.raw: not a raw frame container (wrong magic" "$work/err.txt"
    printf 'garbage' >"$work/seq/visible/00003v.png"
    "$rig" convert "$work/seq/visible" "$work/w.rgbtraw" 2>"$work/err.txt" && fail "took a bad image"
    expect_in "00003v.png: frame 3: cannot decode" "$work/err.txt"
    ;;
  convert-overflowing-count)
    # 320x240 GREY records are 75 × 1024 bytes: 10 + 2^54 of them wrap around 2^64 to the 10
    # the file holds, and 2^63 of them to 0.
    "$rig" make-sequence --out "$work/seq" --frames 10 >/dev/null || fail "make-sequence"
    "$rig" convert "$work/seq/infrared" "$work/ir.rgbtraw" >/dev/null || fail "convert exited $?"
    for count in 18014398509481994 9223372036854775808; do
      python3 -c "import struct,sys; f=open(sys.argv[1],'r+b'); f.seek(40); f.write(struct.pack('<Q', int(sys.argv[2])))" \
        "$work/ir.rgbtraw" "$count" || fail "writing the count"
      "$rig" convert "$work/ir.rgbtraw" "$work/out" 2>"$work/err.txt" && fail "converted count $count"
      expect_in "ir.rgbtraw: truncated: frame 11 of $count is cut short" "$work/err.txt"
      expect_in "the frame count is at byte 40" "$work/err.txt"
      [ ! -e "$work/out" ] && [ ! -e "$work/out.partial" ] || fail "a refused conversion left output"
      "$rig" camera-test --device "$work/ir.rgbtraw" --seconds 1 >"$work/out.txt" 2>"$work/err.txt" &&
        fail "camera-test served count $count: $(cat "$work/out.txt")"
      expect_in "frame 11 of $count is cut short" "$work/err.txt"
    done
    ;;
  convert-streams)
    # 150 frames of 640x480 BGR are 138 MB: converting either way holds about one at a time.
    "$rig" make-sequence --out "$work/seq" --frames 150 --width 640 --height 480 >/dev/null ||
      fail "make-sequence"
    python3 - "$rig" "$work" <<'PY' || fail "convert held more than a frame at a time"
import os, subprocess, sys
rig, work = sys.argv[1], sys.argv[2]
for source, target in ((f"{work}/seq/visible", f"{work}/v.rgbtraw"), (f"{work}/v.rgbtraw", f"{work}/back")):
    child = subprocess.Popen([rig, "convert", source, target], stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    peak_mb = usage.ru_maxrss / 1024
    print(f"convert {source} -> {target}: peak RSS {peak_mb:.0f} MB")
    if status != 0 or peak_mb > 80:
        sys.exit(1)
PY
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
