#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig capture` as a user runs it; exit 77 means skipped.
# Usage: capture_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: capture-*, symlink-loop
#   (a capture, then a replay, into a symlink loop)
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  capture-session)
    "$rig" capture --out "$work/s" --virtual-clock --seconds 3 --width 320 --height 240 \
      >"$work/out.txt" 2>/dev/null || fail "capture exited $?"
    expect_in "recorded 90 pairs to $work/s; dropped 0" "$work/out.txt"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/s/$f")" -eq 90 ] || fail "$f does not have 90 lines"
    done
    # SGT's confidence (in [0, 1]), its two modality weights (each in [0, 1], not both 0 on 80
    # or more of the 90 frames) and its state. END runs after `exit` too, so a bad line is
    # carried there.
    awk -F, 'NF != 4 || $1 !~ /^[01]\.[0-9]+$/ || $1 > 1 || $2 < 0 || $2 > 1 || $3 < 0 || $3 > 1 ||
        $4 !~ /^(tracking|uncertain|lost)$/ { bad = 1; exit } $2 + $3 > 0 { w++ }
      END { exit bad || w < 80 }' "$work/s/tracker.txt" ||
      fail "tracker.txt is not c,r_visible,r_infrared,state"
    [ -f "$work/s/visible/00090v.png" ] && [ -f "$work/s/infrared/00090i.png" ] || fail "images"
    expect_in "annotations: tracker output" "$work/s/session.yaml"
    expect_in "software_version:" "$work/s/session.yaml"
    "$rig" convert "$work/s/infrared" "$work/ir.rgbtraw" >"$work/conv.txt" || fail "unreadable"
    expect_in "90 frames 320x240 Y16 , with timestamps" "$work/conv.txt"  # 16-bit thermal kept
    "$rig" capture --out "$work/s" --virtual-clock --seconds 1 2>"$work/err.txt" && fail "overwrote"
    expect_in "the session already exists; --append adds to it" "$work/err.txt"
    "$rig" capture --out "$work/s" --append --virtual-clock --seconds 1 --width 320 --height 240 \
      >/dev/null 2>&1 || fail "append exited $?"
    [ "$(wc -l <"$work/s/visible.txt")" -eq 120 ] && [ -f "$work/s/visible/00120v.png" ] ||
      fail "append did not number on"
    ;;
  capture-killed)
    "$rig" capture --out "$work/s" --seconds 30 --width 320 --height 240 >/dev/null 2>&1 &
    pid=$!
    sleep 4
    kill -9 "$pid"
    wait "$pid" 2>/dev/null
    n=$(wc -l <"$work/s/visible/timestamps.txt")
    [ "$n" -gt 10 ] || fail "only $n frames before the kill"
    for f in infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
      m=$(wc -l <"$work/s/$f")
      [ "$m" -ge $((n - 1)) ] && [ "$m" -le $((n + 1)) ] || fail "$f has $m lines for $n frames"
      [ -z "$(tail -c 1 "$work/s/$f")" ] || fail "$f ends in a torn line"
    done
    # Every complete image decodes: convert reads them all and names any it cannot.
    "$rig" convert "$work/s/visible" "$work/v.rgbtraw" >/dev/null 2>"$work/err.txt" ||
      grep -q "timestamps for" "$work/err.txt" || fail "a torn image: $(cat "$work/err.txt")"
    complete=$(wc -l <"$work/s/visible.txt")
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/s/$f")" -lt "$complete" ] && complete=$(wc -l <"$work/s/$f")
    done
    before=$(frames_sum "$work/s" "$complete")
    "$rig" session repair "$work/s" >"$work/repair.txt" || fail "repair exited $?"
    expect_in "$complete complete frames" "$work/repair.txt"
    capture_sim --out "$work/s" --append --seconds 1 >/dev/null 2>&1 ||
      fail "append after the repair exited $?"
    m=$(wc -l <"$work/s/visible.txt")
    [ "$m" -eq $((complete + 30)) ] || fail "$m lines after appending 30 to $complete"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/s/$f")" -eq "$m" ] || fail "$f disagrees after the repair"
    done
    [ "$(frames_sum "$work/s" "$complete")" = "$before" ] || fail "the repair changed kept frames"
    "$rig" convert "$work/s/visible" "$work/v2.rgbtraw" >/dev/null || fail "unreadable after append"
    ;;
  capture-disk-full)
    # A 3 MB tmpfs fills after about 15 pairs; without the right to mount, a 90 KB file-size
    # limit makes the first image fail the same way.
    mkdir -p "$work/disk"
    if mount -t tmpfs -o size=3m tmpfs "$work/disk" 2>/dev/null; then
      trap 'umount "$work/disk"; rm -rf "$work"' EXIT
      limit=unlimited
    else
      limit=90
    fi
    capture_sim --out "$work/disk/s" --cycles 5 >/dev/null 2>&1 || fail "first capture exited $?"
    before=$(frames_sum "$work/disk/s" 5)
    (
      ulimit -f "$limit"
      capture_sim --out "$work/disk/s" --append --seconds 2 >"$work/out.txt" 2>"$work/err.txt"
    ) && fail "capture exited 0 on a full disk"
    expect_in "recording stopped, tracking goes on:" "$work/err.txt"
    expect_in "rgbt-rig: the session is short of the run: recording stopped:" "$work/err.txt"
    grep -qE "No space left on device|File too large" "$work/err.txt" || fail "no reason given"
    expect_in "cycles 60 in 2.0 s" "$work/out.txt"  # the loop ran to the end
    expect_in "recording stopped:" "$work/out.txt"
    n=$(wc -l <"$work/disk/s/visible.txt")
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/disk/s/$f")" -eq "$n" ] || fail "$f disagrees with visible.txt"
    done
    [ -f "$work/disk/s/infrared/$(printf %05d "$n")i.png" ] || fail "frame $n"
    [ "$(frames_sum "$work/disk/s" 5)" = "$before" ] || fail "the full disk cost earlier frames"
    expect_in "recording_stopped:" "$work/disk/s/session.yaml"
    ;;
  capture-append-refused)
    # Onto what is not a session, or a session of other frames: refused, not a byte written.
    "$rig" make-sequence --out "$work/seq" --frames 20 >/dev/null || fail "make-sequence"
    before=$(tree_sum "$work/seq")
    capture_sim --out "$work/seq" --append --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "appended to a make-sequence output"
    expect_in "$work/seq/session.yaml: not a capture session of rgbt-rig" "$work/err.txt"
    [ "$(tree_sum "$work/seq")" = "$before" ] || fail "the refused append changed the sequence"
    [ -e "$work/seq/.capture.lock" ] && fail "the refused append left a lock file"
    echo "frames: 20" >"$work/seq/session.yaml"
    capture_sim --out "$work/seq" --append --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "appended under a session.yaml this software did not write"
    capture_sim --out "$work/s" --seconds 1 >/dev/null 2>&1 || fail "capture exited $?"
    before=$(tree_sum "$work/s")
    "$rig" capture --out "$work/s" --append --virtual-clock --seconds 1 --width 160 --height 120 \
      >/dev/null 2>"$work/err.txt" && fail "appended frames of another size"
    expect_in "00001v.png: the session's frames are 320x240 8-bit colour, this capture's 160x120 8-bit colour" "$work/err.txt"
    [ "$(tree_sum "$work/s")" = "$before" ] || fail "the refused append changed the session"
    ;;
  capture-lock)
    "$rig" capture --out "$work/s" --seconds 30 --width 320 --height 240 >/dev/null 2>&1 &
    pid=$!
    for _ in $(seq 50); do [ -f "$work/s/visible/00010v.png" ] && break; sleep 0.2; done
    capture_sim --out "$work/s" --append --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "a second writer was let in"
    expect_in "$work/s: another rgbt-rig (pid $pid) is writing this session" "$work/err.txt"
    "$rig" session repair "$work/s" 2>"$work/err.txt" && fail "repaired a session being written"
    expect_in "another rgbt-rig (pid $pid)" "$work/err.txt"
    kill -INT "$pid"
    wait "$pid" || fail "the first capture exited $?"
    n=$(wc -l <"$work/s/visible.txt")
    [ "$(ls "$work/s/visible" | grep -c 'v.png$')" -eq "$n" ] || fail "images and lines disagree"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/s/$f")" -eq "$n" ] || fail "$f disagrees: two writers interleaved"
    done
    ;;
  capture-segments)
    capture_sim --out "$work/s" --seconds 1 >/dev/null 2>&1 || fail "capture exited $?"
    sed -n '/^segments:/,$p' "$work/s/session.yaml" >"$work/first.yaml"
    before=$(frames_sum "$work/s" 30)
    printf '# the second segment\nrig: sim\n' >"$work/second.yaml"
    capture_sim --out "$work/s" --append --config "$work/second.yaml" --cycles 10 \
      >/dev/null 2>&1 || fail "append exited $?"
    sed -n '/^segments:/,$p' "$work/s/session.yaml" >"$work/both.yaml"
    head -c "$(wc -c <"$work/first.yaml")" "$work/both.yaml" | cmp -s - "$work/first.yaml" ||
      fail "the first segment's record changed"
    [ "$(grep -c '^  - started:' "$work/both.yaml")" -eq 2 ] || fail "not two segments"
    expect_in "    first_frame: 31" "$work/both.yaml"
    expect_in "      # the embedded defaults (rig: sim)" "$work/both.yaml"
    expect_in "      # the second segment" "$work/both.yaml"
    expect_in "frames: 40" "$work/s/session.yaml"
    expect_in "infrared_frames: 320x240 16-bit grey" "$work/s/session.yaml"
    [ "$(frames_sum "$work/s" 30)" = "$before" ] || fail "the append changed earlier frames"
    python3 - "$work/s/session.yaml" <<'PY' || fail "session.yaml is not YAML with two segments"
import sys, yaml
first, second = yaml.safe_load(open(sys.argv[1]))["segments"]
assert (first["first_frame"], first["frames"], second["first_frame"], second["frames"]) == (1, 30, 31, 10)
assert second["configuration"].startswith("# the second segment"), second
PY
    # A session.yaml from before segments were kept becomes the first segment, as it was.
    capture_sim --out "$work/old" --cycles 5 >/dev/null 2>&1 || fail "capture exited $?"
    printf '%s\n' "# rgbt-rig capture session (RGBT234 layout; docs/sessions.md)" \
      "software_version: 0.0.9" "started: 2026-01-02T03:04:05Z" "frames: 5" \
      "configuration: |" "  # the old run" >"$work/old/session.yaml"
    rm "$work/old/tracker.txt"  # sessions of 0.0.9 had no tracker record: the append adds none
    capture_sim --out "$work/old" --append --cycles 3 >/dev/null 2>&1 || fail "append exited $?"
    [ ! -e "$work/old/tracker.txt" ] && [ "$(wc -l <"$work/old/turntable.txt")" -eq 8 ] ||
      fail "the append to a session without tracker.txt did not go on as the session was"
    python3 - "$work/old/session.yaml" <<'PY' || fail "the old session.yaml is not the first segment"
import sys, yaml
first, second = yaml.safe_load(open(sys.argv[1]))["segments"]
assert first == {"software_version": "0.0.9", "started": first["started"], "frames": 5,
                 "configuration": "# the old run\n"} and first["started"].year == 2026, first
assert second["first_frame"] == 6, second
PY
    ;;
  symlink-loop)
    ln -s loop "$work/loop"
    capture_sim --out "$work/loop/s" --seconds 1 >/dev/null 2>"$work/err.txt" &&
      fail "captured into a symlink loop"
    expect_in "rgbt-rig: $work/loop" "$work/err.txt"
    expect_in "Too many levels of symbolic links" "$work/err.txt"
    grep -q "filesystem error" "$work/err.txt" && fail "the library's raw text: $(cat "$work/err.txt")"
    "$rig" replay "$work/loop" 2>"$work/err.txt" && fail "replayed a symlink loop"
    grep -q "filesystem error" "$work/err.txt" && fail "the library's raw text: $(cat "$work/err.txt")"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
