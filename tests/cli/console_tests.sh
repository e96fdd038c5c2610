#!/usr/bin/env bash
# End-to-end checks of the rig's console through `rgbt-rig ctl` and curl; exit 77 means skipped.
# Usage: console_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: console-*
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  console-ctl)
    # The console of a running rig, driven by `ctl` and curl as an operator's script would.
    start_with_console run --seconds 60 --width 320 --height 240 --console 127.0.0.1:0
    [ "$(stat -c %a "$token_file")" = 600 ] || fail "$token_file: mode $(stat -c %a "$token_file")"
    ctl() { "$rig" ctl "$url" "$@"; }
    ctl estop 2>"$work/ctl.txt" && fail "an e-stop without the token was taken"
    expect_in "rgbt-rig: ctl: 401: missing or wrong token" "$work/ctl.txt"
    ctl status --token wrong-token-0123456789 2>"$work/ctl.txt" && fail "a wrong token read"
    ctl target visible 300 10 40 40 --token-file "$token_file" 2>"$work/ctl.txt" &&
      fail "a box outside the frame was taken"
    expect_in "ctl: 400: /api/target: box: [300,10,40,40] does not lie inside the 320x240 frame" \
      "$work/ctl.txt"
    ctl target visible 120 90 40 60 --token-file "$token_file" >"$work/target.json" ||
      fail "target: $(cat "$work/target.json")"
    expect_in '"target":[120,90,40,60]' "$work/target.json"
    curl -s --max-time 2 "${url}stream/visible?token=$(cat "$token_file")" -o "$work/stream.bin"
    expect_in "Content-Type: image/jpeg" "$work/stream.bin"
    # A jog from a shell is held for its length, then the table stops; without one it is refused.
    ctl jog right --token-file "$token_file" 2>"$work/ctl.txt" && fail "a jog of no length ran"
    expect_in "ctl jog: needs --seconds S or --degrees D" "$work/ctl.txt"
    ctl jog right --seconds 0 --token-file "$token_file" 2>"$work/ctl.txt" && fail "--seconds 0"
    expect_in "ctl jog: --seconds 0 is outside (0, 600]" "$work/ctl.txt"
    ctl jog right --degrees 3 --token-file "$token_file" >"$work/jog.json" ||
      fail "jog: $(cat "$work/jog.json")"
    expect_in '"jog":"right"' "$work/jog.json"
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); sys.exit(j["turned_deg"] < 3)' \
      "$work/jog.json" || fail "turned less than 3 deg: $(cat "$work/jog.json")"
    sleep 1
    ctl status --token-file "$token_file" >"$work/status.json" || fail "status"
    python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1]))["table"]["rate_deg_s"] != 0)' \
      "$work/status.json" || fail "the table still turns after the jog: $(cat "$work/status.json")"
    ctl estop --token-file "$token_file" >/dev/null || fail "estop"
    sleep 0.5
    ctl status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"state":"e-stop"' "$work/status.json"
    expect_in '"hold":"e-stop command"' "$work/status.json"
    ctl jog left --seconds 1 --token-file "$token_file" 2>"$work/ctl.txt" &&
      fail "jogged while e-stopped"
    expect_in "the table is held: e-stop command" "$work/ctl.txt"
    ctl record-start walk-01 --token-file "$token_file" 2>"$work/ctl.txt" &&
      fail "recorded with no console.record_root"
    expect_in "ctl: 409: /api/record/start: recording needs console.record_root" "$work/ctl.txt"
    kill -INT "$pid"
    wait "$pid" || fail "run exited $? after SIGINT"
    expect_in "turntable stopped: e-stop command (latched until reset)" "$work/out.txt"
    ;;
  console-record-disk-full)
    # A console's recording is refused, naming the space, on a root with less than a session
    # needs (a 64 MB tmpfs), and leaves nothing there.
    mkdir -p "$work/disk"
    mount -t tmpfs -o size=64m tmpfs "$work/disk" 2>/dev/null ||
      { echo "SKIPPED: no right to mount a tmpfs"; exit 77; }
    printf 'sim: {width: 320, height: 240}\nconsole: {record_root: %s}\n' "$work/disk" \
      >"$work/rig.yaml"
    start_with_console run --config "$work/rig.yaml" --seconds 60 --console 127.0.0.1:0
    trap 'kill "$pid" 2>/dev/null; umount "$work/disk"; rm -rf "$work" "$token_file"' EXIT
    "$rig" ctl "$url" record-start walk-01 --token-file "$token_file" 2>"$work/ctl.txt" &&
      fail "recorded onto a full disk"
    expect_in "MiB free; a session needs at least 256" "$work/ctl.txt"
    [ -z "$(ls -A "$work/disk")" ] || fail "the refused recording left $(ls -A "$work/disk")"
    "$rig" ctl "$url" status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"state":"tracking"' "$work/status.json"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
