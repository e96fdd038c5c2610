#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig replay` as a user runs it; exit 77 means skipped.
# Usage: replay_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: replay-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  replay-console)
    # The console over a replayed session, on the real clock only.
    "$rig" capture --out "$work/s" --virtual-clock --seconds 4 --width 320 --height 240 \
      >/dev/null 2>&1 || fail "capture exited $?"
    "$rig" replay "$work/s" --console 127.0.0.1:0 >/dev/null 2>"$work/err.txt" &&
      fail "a console over the virtual clock was served"
    expect_in "--console requires --realtime" "$work/err.txt"
    start_with_console replay "$work/s" --realtime --console 127.0.0.1:0
    "$rig" ctl "$url" status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"frame":{"height":240,"width":320}' "$work/status.json"
    # The replayed loop takes the console's commands: tracking stops, then restarts on a box.
    "$rig" ctl "$url" track-stop --token-file "$token_file" >/dev/null || fail "track-stop"
    sleep 0.3
    "$rig" ctl "$url" status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"state":"idle"' "$work/status.json"
    "$rig" ctl "$url" target visible 120 90 40 60 --token-file "$token_file" >"$work/target.json" ||
      fail "target: $(cat "$work/target.json")"
    sleep 0.3
    "$rig" ctl "$url" status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"state":"tracking"' "$work/status.json"
    curl -s --max-time 1 "${url}stream/visible?token=$(cat "$token_file")" -o "$work/stream.bin"
    expect_in "Content-Type: image/jpeg" "$work/stream.bin"
    wait "$pid" || fail "replay exited $?"
    expect_in "replayed $work/s (120 frames, real time), sgt" "$work/out.txt"
    ;;
  replay-deterministic)
    "$rig" capture --out "$work/s" --virtual-clock --seconds 3 --width 320 --height 240 \
      >/dev/null 2>&1 || fail "capture exited $?"
    for run in 1 2; do
      "$rig" replay "$work/s" --virtual-clock --out "$work/out$run" --stats "$work/st$run.json" \
        >"$work/replay$run.txt" 2>/dev/null || fail "replay exited $?"
    done
    for f in boxes.txt turntable.txt gpio-trace.txt; do
      cmp "$work/out1/$f" "$work/out2/$f" || fail "$f differs between two virtual-clock replays"
    done
    [ "$(wc -l <"$work/out1/boxes.txt")" -eq 90 ] || fail "not every frame tracked"
    expect_in "replayed $work/s (90 frames, virtual clock), sgt" "$work/replay1.txt"
    expect_in '"cycles":' "$work/st1.json"
    "$rig" make-sequence --out "$work/seq" --frames 40 >/dev/null || fail "make-sequence"
    "$rig" replay "$work/seq" --out "$work/seqout" >/dev/null 2>&1 || fail "replay of a sequence"
    [ "$(wc -l <"$work/seqout/boxes.txt")" -eq 40 ] || fail "sequence frames not all tracked"
    head -n 60 "$work/s/visible.txt" >"$work/cut" && mv "$work/cut" "$work/s/visible.txt"
    "$rig" replay "$work/s" >"$work/out.txt" 2>"$work/err.txt" || fail "replay of an interrupted session"
    expect_in "replayed $work/s (60 frames" "$work/out.txt"
    expect_in "replay takes its 60 complete frames and leaves out 30 lines of" "$work/err.txt"
    "$rig" replay "$work/nowhere" 2>"$work/err.txt" && fail "replayed nothing"
    expect_in "not a session or sequence" "$work/err.txt"
    ;;
  replay-recorded-config)
    # A replay runs on the configuration the session recorded (a servo gain and a thermal age not
    # the defaults), unless --config names another.
    printf 'rig: sim\nloop:\n  thermal_max_age_ms: 40\nservo:\n  kp: 2.5\n' >"$work/c.yaml"
    : >"$work/defaults.yaml"
    "$rig" capture --config "$work/c.yaml" --out "$work/s" --virtual-clock --seconds 3 \
      --width 320 --height 240 >/dev/null 2>&1 || fail "capture exited $?"
    expect_in "kp: 2.5" "$work/s/session.yaml"
    "$rig" replay "$work/s" --out "$work/own" >/dev/null 2>&1 || fail "replay exited $?"
    "$rig" replay "$work/s" --config "$work/c.yaml" --out "$work/same" >/dev/null 2>&1 ||
      fail "replay --config exited $?"
    "$rig" replay "$work/s" --config "$work/defaults.yaml" --out "$work/defaults" >/dev/null 2>&1 ||
      fail "replay --config defaults exited $?"
    for f in boxes.txt turntable.txt gpio-trace.txt; do
      cmp "$work/own/$f" "$work/same/$f" || fail "$f: the session's configuration and --config of the same file differ"
    done
    cmp -s "$work/own/turntable.txt" "$work/defaults/turntable.txt" &&
      fail "the replay turned the table as the defaults do: the session's servo gain was not used"
    "$rig" replay "$work/s" --config "$work/nowhere.yaml" 2>"$work/err.txt" && fail "replayed on a missing configuration"
    expect_in "$work/nowhere.yaml: cannot read the configuration: no such file" "$work/err.txt"
    sed -i 's/    configuration: |/    configuration: |\n      servo: {kp: -1}/' "$work/s/session.yaml"
    "$rig" replay "$work/s" 2>"$work/err.txt" && fail "replayed on a recorded configuration that is refused"
    expect_in "$work/s/session.yaml: segment 1's configuration:" "$work/err.txt"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
