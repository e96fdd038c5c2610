#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig config --check` as a user runs it; exit 77 means skipped.
# Usage: config_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: config-check*
source "$(dirname "$0")/cli_support.sh" || exit 1

# config_refused NAME TEXT EXPECTED: `config --check` refuses a file holding TEXT with EXPECTED.
config_refused() {
  printf '%b' "$2" >"$work/$1"
  "$rig" config --check "$work/$1" 2>"$work/err.txt" && fail "config --check took $1: $2"
  expect_in "$3" "$work/err.txt"
}

case "$case_name" in
  config-check)
    config="$checkout/config"
    "$rig" config --check "$config/sim.yaml" >"$work/out.txt" || fail "sim.yaml refused"
    expect_in "sim.yaml: valid (rig: sim" "$work/out.txt"
    "$rig" config --check "$config/rig.yaml" >"$work/out.txt" 2>"$work/err.txt" || fail "rig.yaml refused"
    expect_in "rig.yaml: valid (rig: hardware" "$work/out.txt"
    [ -e /etc/rgbt-rig/calibration.yaml ] ||
      expect_in "warning: calibration.file /etc/rgbt-rig/calibration.yaml does not exist yet" "$work/err.txt"
    config_refused a.yaml 'loop:\n  period_ms: 33\n  perod: 3\n' 'a.yaml:3: unknown key "loop.perod" (known: period_ms'
    config_refused b.yaml 'turntable:\n  microsteps: lots\n' 'b.yaml:2: turntable.microsteps: "lots" is not an integer'
    config_refused c.yaml 'gpio:\n  step: {chip: gpiochip0, ofset: 3}\n' 'c.yaml:2: unknown key "gpio.step.ofset"'
    config_refused d.yaml 'loop: [1, 2\n' "d.yaml:2:"
    "$rig" run --config "$config/sim.yaml" --virtual-clock --seconds 2 --width 320 --height 240 \
      >"$work/out.txt" 2>/dev/null || fail "run --config sim.yaml exited $?"
    expect_in "cycles 60 in 2.0 s" "$work/out.txt"
    ;;
  config-check-profiles)
    # Every camera profile in config/cameras is a valid configuration as it stands.
    for profile in "$checkout"/config/cameras/*.yaml; do
      "$rig" config --check "$profile" >"$work/out.txt" 2>&1 || fail "$profile: $(cat "$work/out.txt")"
    done
    [ "$(ls "$checkout"/config/cameras/*.yaml | wc -l)" -ge 6 ] || fail "profiles missing"
    ;;
  config-check-ranges)
    # What `run` refuses, `config --check` refuses with the same words, and it reads the files
    # the configuration names.
    config_refused kp.yaml 'servo: {kp: -5}\n' 'kp.yaml:1: servo.kp: -5 is outside (0, 100]'
    config_refused w.yaml 'sim: {width: 0}\n' 'w.yaml:1: sim.width: 0 is outside [32, 4096]'
    config_refused tw.yaml 'sim: {thermal_width: 16}\n' "tw.yaml:1: sim.thermal_width: 16 is outside [32, 4096] (32: the tracker's patch grid; 4096: the frame pools); 0 takes the CCD's"
    config_refused tf.yaml 'sim: {thermal_fps: 0.5}\n' 'tf.yaml:1: sim.thermal_fps: 0.5 is outside [1, 1000]'
    config_refused tv.yaml 'sim: {thermal_hfov_deg: 180}\n' 'tv.yaml:1: sim.thermal_hfov_deg: 180 is outside [0, 180)'
    printf 'tracker: nosuch\n' >"$work/t.yaml"
    "$rig" config --check "$work/t.yaml" 2>"$work/check.txt" && fail "config --check took tracker nosuch"
    "$rig" run --config "$work/t.yaml" --virtual-clock --cycles 5 2>"$work/run.txt" &&
      fail "run took tracker nosuch"
    expect_in 't.yaml:1: tracker: unknown tracker "nosuch" (known: sgt, ' "$work/check.txt"
    cmp -s "$work/check.txt" "$work/run.txt" || fail "config --check and run differ: $(cat "$work/check.txt" "$work/run.txt")"
    "$rig" run --virtual-clock --cycles 5 --tracker nosuch 2>"$work/err.txt" && fail "run took --tracker nosuch"
    expect_in 'unknown tracker "nosuch" (known: sgt, ' "$work/err.txt"
    printf 'model: translation\nmatrix: [[1, 0, .nan], [0, 1, 0]]\ndx: 0\ndy: 0\nsize: [640, 480]\ncreated: 2026-12-01T00:00:00Z\nvisible_camera: a\ninfrared_camera: b\n' >"$work/calib.yaml"
    printf 'calibration: {file: %s}\n' "$work/calib.yaml" >"$work/c.yaml"
    "$rig" config --check "$work/c.yaml" 2>"$work/err.txt" && fail "config --check took a NaN calibration"
    expect_in 'calib.yaml:2: matrix: ".nan" is not a finite number' "$work/err.txt"
    "$rig" run --config "$work/c.yaml" --virtual-clock --cycles 5 2>"$work/err.txt" &&
      fail "run took a NaN calibration"
    expect_in 'calib.yaml:2: matrix: ".nan" is not a finite number' "$work/err.txt"
    timeout 10 "$rig" config --check /dev/zero 2>"$work/err.txt"
    [ $? -eq 1 ] || fail "config --check /dev/zero did not stop with an error"
    expect_in '/dev/zero: cannot read the configuration: not a regular file' "$work/err.txt"
    config_refused dup.yaml 'loop:\n  period_ms: 33\n  period_ms: 50\n' 'dup.yaml:3: key "loop.period_ms" given twice (first on line 2)'
    config_refused two.yaml 'tracker: sgt\n---\ntracker: kcf\n' 'two.yaml:3: a second YAML document'
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
