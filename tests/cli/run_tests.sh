#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig run`, alone and under scripts/loop-trace.sh; exit 77 means skipped.
# Usage: run_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: run-*, drift-while-turning, loop-trace,
#   kernel-devices-guest (run-kernel-devices' half, inside the guest)
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  run-sim-virtual)
    "$rig" run --virtual-clock --seconds 12 --width 320 --height 240 --stats "$work/stats.json" \
      >"$work/out.txt" 2>"$work/status.txt" || fail "run exited $?"
    expect_in "simulated rig, sgt, 320x240, virtual clock" "$work/out.txt"
    expect_in "cycles 360 in 12.0 s" "$work/out.txt"
    expect_in "misses 0" "$work/out.txt"
    for key in '"cycles":360' '"misses":0' '"lateness_us":{"p50":' '"compute_us":{"p50":' \
      '"drops":0' '"centre_error_px":{"p50":' '"tracking_success":'; do
      expect_in "$key" "$work/stats.json"
    done
    python3 - "$work/stats.json" <<'PY' || fail "the loop did not keep the target"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["tracking_success"] >= 0.95, s
assert s["centre_error_px"]["p95"] < 0.05 * 320, s
PY
    [ "$(grep -c ' fps ' "$work/status.txt")" -ge 10 ] || fail "no status line each second"
    ;;
  run-sim-thermal-boson640)
    # A 640x512 thermal band behind a 50 deg lens (a Boson 640 with its 8.7 mm lens) beside a
    # 320x240 CCD at 40 deg: registered onto the CCD's grid by the lenses' scale, the loop keeps
    # the closed-loop goals, and the drift monitor finds the bands on one grid (SGT keeps the
    # target on the CCD alone, so only the residual shows a misregistered band: the identity
    # in place of the lenses' scale leaves every estimate not confident).
    printf 'sim: {thermal_width: 640, thermal_height: 512, thermal_hfov_deg: 50}\ncalibration: {drift_every: 30}\n' \
      >"$work/b.yaml"
    "$rig" run --config "$work/b.yaml" --virtual-clock --seconds 12 --width 320 --height 240 \
      --stats "$work/stats.json" >"$work/out.txt" 2>/dev/null || fail "run exited $?"
    python3 - "$work/stats.json" <<'PY' || fail "the loop did not keep the target"
import json, sys
s = json.load(open(sys.argv[1]))
print("640x512 at 50 deg: tracking success", s["tracking_success"], "centre error p95",
      s["centre_error_px"]["p95"], "px")
assert s["tracking_success"] >= 0.95, s
assert s["centre_error_px"]["p95"] < 0.05 * 320, s
a = s["alignment_residual_px"]
print("residual", a)
assert a["estimates"] - a["not_confident"] >= a["estimates"] / 2, a
assert abs(a["dx"]) < 0.5 and abs(a["dy"]) < 0.5, a
PY
    ;;
  run-sim-thermal-lepton-8hz)
    # A 160x120 band behind a 57 deg lens at 8.7 Hz (a Lepton 3.5) beside the 320x240 CCD at
    # 30 Hz, through the whole scenario (the crossover, the pole) at two loop phases: every CCD
    # frame is tracked, a third of them with a thermal frame reused from an earlier cycle and
    # moved for the turn since it was exposed, the rest within the skew or on the CCD alone, and
    # the closed-loop goals hold.
    for phase in 5 25; do
      printf 'sim: {thermal_width: 160, thermal_height: 120, thermal_hfov_deg: 57, thermal_fps: 8.7}\nloop: {phase_ms: %s}\n' \
        "$phase" >"$work/l.yaml"
      "$rig" run --config "$work/l.yaml" --virtual-clock --seconds 22 --width 320 --height 240 \
        --stats "$work/stats.json" >"$work/out.txt" 2>/dev/null || fail "run exited $?"
      expect_in "thermal frames reused" "$work/out.txt"
      python3 - "$work/stats.json" "$phase" <<'PY' || fail "the loop did not keep the target"
import json, sys
s = json.load(open(sys.argv[1]))
age = s["thermal_age_ms"]
print("160x120 at 8.7 Hz, phase", sys.argv[2], "ms: tracking success", s["tracking_success"],
      "centre error p95", s["centre_error_px"]["p95"], "px; tracked", s["tracked"], "of",
      s["cycles"], "cycles, thermal reused", s["thermal_reused"], "unpaired", s["unpaired"],
      "age", age)
assert s["tracking_success"] >= 0.95, s
assert s["centre_error_px"]["p95"] <= 0.05 * 320, s
assert s["tracked"] >= s["cycles"] - 2, s
assert s["thermal_reused"] >= s["tracked"] / 4, s
assert age["max"] <= 60, s
PY
    done
    ;;
  run-thermal-size-refused)
    # A calibration made with a 160x120 core, on the rig once a 640x512 one sits there.
    printf 'model: translation\nmatrix: [[1, 0, 1], [0, 1, 0]]\ndx: 1\ndy: 0\nsize: [320, 240]\nthermal_size: [160, 120]\ncreated: %s\nvisible_camera: "simulated CCD"\ninfrared_camera: "simulated thermal camera"\n' \
      "$(date -u +%Y-%m-%dT%H:%M:%SZ)" >"$work/calib.yaml"
    printf 'calibration: {file: %s}\nsim: {misalign_x_px: 1, thermal_width: 640, thermal_height: 512}\n' \
      "$work/calib.yaml" >"$work/c.yaml"
    "$rig" run --config "$work/c.yaml" --virtual-clock --cycles 5 --width 320 --height 240 \
      2>"$work/err.txt" && fail "ran with a calibration for another thermal size"
    expect_in "calib.yaml: measured with the thermal camera at 160x120, but it gives 640x512" \
      "$work/err.txt"
    ;;
  run-sim-occlusion)
    # The pole covers part of the target about 3.5 s in. At these loop phases the frames caught
    # it so that SGT's box shrank off the occluded side, 0.70x in 8 frames, and stayed small
    # (tracking success 28% and 29%) until scale changes were given a cost.
    for phase in 5 25; do
      printf 'loop: {phase_ms: %s}\n' "$phase" >"$work/phase.yaml"
      rm -f "$work/stats.json"
      "$rig" run --config "$work/phase.yaml" --virtual-clock --cycles 400 \
        --stats "$work/stats.json" >"$work/out.txt" 2>/dev/null || fail "run exited $?"
      python3 - "$work/stats.json" <<'PY' || fail "lost the target's size at phase_ms $phase"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["tracking_success"] >= 0.95, s
PY
    done
    ;;
  run-sighup)
    # A closed terminal (or `systemctl reload` mistaken) stops the rig as SIGTERM does.
    "$rig" run --seconds 60 --width 320 --height 240 >"$work/out.txt" 2>"$work/err.txt" &
    pid=$!
    for _ in $(seq 100); do grep -q " fps " "$work/err.txt" && break; sleep 0.2; done  # looping
    kill -HUP "$pid"
    wait "$pid" || fail "run exited $? after SIGHUP"
    expect_in "simulated rig, sgt, 320x240, real time" "$work/out.txt"
    expect_in "loop lateness p50" "$work/out.txt"
    ;;
  run-number-ranges)
    # Each refused before anything runs, with the option, the range and why.
    check_refused() {
      local expected=$1; shift
      timeout 20 "$rig" run --virtual-clock "$@" >"$work/out.txt" 2>"$work/err.txt"
      local status=$?
      [ $status -ne 0 ] && [ $status -ne 124 ] || fail "run $* was not refused ($(cat "$work/out.txt" "$work/err.txt"))"
      expect_in "$expected" "$work/err.txt"
    }
    check_refused '--seconds: -1 is outside [0, 2678400]' --seconds -1
    # Under one cycle it would round to 0 cycles, which means until stopped.
    check_refused '--seconds 0.03 is under one cycle of the loop (33.333333 ms); 0 runs until stopped' --seconds 0.03
    check_refused '--cycles: 0 is outside [1, 1e+12] (at least one cycle)' --cycles 0
    check_refused '--width: 0 is outside [32, 4096]' --width 0 --cycles 5
    check_refused '--width: -640 is outside [32, 4096]' --width -640 --cycles 5
    check_refused '--width: 100000 is outside [32, 4096] (32: the tracker' --width 100000 --height 100000 --cycles 5
    check_refused '--height: 100000 is outside [32, 4096]' --height 100000 --cycles 5
    check_refused '--seconds: nan is outside' --seconds nan
    for args in "make-sequence --out $work/s --frames 0|--frames: 0 is outside [1, 100000]" \
                "camera-test --device fake --width 0|--width: 0 is outside [32, 4096]" \
                "camera-test --device fake --fps -5|--fps: -5 is outside [1, 1000]" \
                "track --sequence $work --jobs 0|--jobs: 0 is outside [1, 256]" \
                "align --visible a.png --infrared b.png --search 0|--search: 0 is outside [1, 64]" \
                "replay $work --fps 0|--fps: 0 is outside [1, 1000]" \
                "replay $work --hfov 180|--hfov: 180 is outside (0, 180)" \
                "replay $work --stats $work/nowhere/st.json|--stats: the folder $work/nowhere does not exist" \
                "convert $work/a $work/b.rgbtraw --fps -1|--fps: -1 is outside [0, 1000]"; do
      # shellcheck disable=SC2086
      timeout 20 "$rig" ${args%%|*} >"$work/out.txt" 2>"$work/err.txt"
      [ $? -ne 0 ] || fail "${args%%|*} was not refused"
      expect_in "${args#*|}" "$work/err.txt"
    done
    [ -e "$work/s" ] && fail "make-sequence --frames 0 wrote a sequence"
    # An image whose header claims a side over 16384 px is refused before it is decoded.
    "$rig" make-sequence --out "$work/big" --frames 3 >/dev/null || fail "make-sequence"
    printf '\x00\x01\x86\xa0\x00\x01\x86\xa0' |
      dd of="$work/big/visible/00002v.png" bs=1 seek=16 conv=notrunc status=none
    "$rig" track --tracker kcf --sequence "$work/big" >/dev/null 2>"$work/err.txt" && fail "tracked a 100000x100000 frame"
    expect_in "00002v.png: claims 100000x100000 pixels, each side at most 16384" "$work/err.txt"
    check_refused "--stats: the folder $work/nowhere does not exist" --cycles 3 --stats "$work/nowhere/st.json"
    [ -e "$work/nowhere" ] && fail "--stats created its folder"
    "$rig" run --virtual-clock --cycles 3 --width 32 --height 32 >"$work/out.txt" 2>&1 ||
      fail "the smallest frame was refused: $(cat "$work/out.txt")"
    ;;
  run-hardware-absent)
    ls /dev/gpiochip* >/dev/null 2>&1 && { echo "SKIPPED: this machine has GPIO chips"; exit 77; }
    "$rig" run --config "$checkout/config/rig.yaml" --seconds 1 2>"$work/err.txt" &&
      fail "ran without hardware"
    expect_in "GPIO STEP (gpiochip0 line 17): cannot open the chip" "$work/err.txt"
    ;;
  run-hardware-dry)
    # The hardware path end to end: the V4L2 backend on the paced in-memory devices, the real
    # capture threads and step thread, fake GPIO lines over the simulated stepper.
    # The in-memory devices show no collimator: without a calibration it refuses, with --force it
    # tracks and says why.
    printf 'rig: hardware\ncameras:\n  visible: {device: fake, format: YUYV}\n  infrared: {device: fake, format: Y16}\ngpio:\n  backend: fake\n' >"$work/dry.yaml"
    "$rig" run --config "$work/dry.yaml" --seconds 3 >/dev/null 2>"$work/err.txt" &&
      fail "tracked on hardware with no calibration"
    expect_in "no calibration: calibration.file names none" "$work/err.txt"
    "$rig" run --config "$work/dry.yaml" --seconds 3 --force --stats "$work/st.json" \
      >"$work/out.txt" 2>"$work/err.txt" || fail "the dry run exited $?"
    expect_in "--force: tracking anyway" "$work/err.txt"
    expect_in "rig, sgt, 640x480, real time" "$work/out.txt"
    expect_in "cycles 90 in 3.0 s, tracked" "$work/out.txt"
    expect_in '"cycles":90' "$work/st.json"
    # A 256x192 core that sends its counts below a picture in one 256x384 YUYV frame: the
    # session's thermal frames are the counts, 16-bit, registered onto the CCD's 640x480 grid.
    cat >"$work/counts.yaml" <<'YAML'
rig: hardware
start_box: {x: 281, y: 181, w: 80, h: 120}
cameras:
  visible: {device: fake, format: YUYV}
  infrared: {device: fake, width: 256, height: 192, format: Y16, fps: 25, packing: counts_below_picture}
gpio: {backend: fake}
YAML
    "$rig" capture --config "$work/counts.yaml" --seconds 2 --force --out "$work/counts" \
      >"$work/out.txt" 2>"$work/err.txt" || { cat "$work/err.txt" >&2; fail "capture exited $?"; }
    grep -q "^recorded [1-9][0-9]* pairs" "$work/out.txt" || fail "$(cat "$work/out.txt")"
    expect_in "infrared_frames: 640x480 16-bit grey" "$work/counts/session.yaml"
    expect_in "fake: the driver grants 15 fps at 256x192" "$work/err.txt"
    sed 's/Y16, fps: 25/YUYV, fps: 25/' "$work/counts.yaml" >"$work/counts-yuyv.yaml"
    "$rig" config --check "$work/counts-yuyv.yaml" >/dev/null 2>"$work/err.txt" &&
      fail "counts below a picture taken in YUYV"
    expect_in "packing counts_below_picture carries 16-bit counts: format Y16, not YUYV" \
      "$work/err.txt"
    ;;
  run-kernel-devices)
    # The hardware path on real kernel drivers: Debian 12's kernel under qemu with vivid cameras
    # and a gpio-sim chip (scripts/kernel-rig.sh, docs/kernel-devices.md); the checks run inside.
    "$checkout/scripts/kernel-rig.sh" bash "$0" kernel-devices-guest "$rig" "$data"
    exit $?
    ;;
  kernel-devices-guest)
    # Inside the guest only. Emulation (TCG) is some 20x slower than the rig: SGT takes ~0.5 s a
    # frame, so deadlines are missed and frames dropped by design here; the checks are on what
    # the kernel's drivers saw and said, and on counts that do not depend on speed.
    [ -n "${KERNEL_RIG_SIM:-}" ] || { echo "SKIPPED: runs inside scripts/kernel-rig.sh"; exit 77; }
    lines=$KERNEL_RIG_SIM
    trace=/sys/kernel/tracing
    pull() { echo "pull-$2" >"$lines/sim_gpio$1/pull"; }  # a switch: down closes it (active-low)
    # The home switch closes 0.5 s after ENABLE asserts, as on a table that starts near home.
    home_switch() {
      until [ "$(cat "$lines/sim_gpio22/value")" = 0 ]; do sleep 0.02; done
      sleep 0.5 && pull 13 down && sleep 0.3 && pull 13 up
    }
    # The unit tests that skip without a real camera or a gpio-sim chip, when they were built.
    units="$(dirname "$rig")/../tests/rgbt_unit_tests"
    if [ -x "$units" ]; then
      RGBT_GPIO_SIM_CHIP=$KERNEL_RIG_CHIP "$units" \
        --gtest_filter='LibgpiodLines.*:V4l2Camera.CapturesFromARealDevice*' >"$work/units.txt" ||
        { cat "$work/units.txt" >&2; fail "the unit tests on real devices"; }
      grep -q "SKIPPED" "$work/units.txt" && { cat "$work/units.txt" >&2; fail "a test skipped"; }
    fi
    "$rig" cameras >"$work/cameras.txt" || fail "cameras exited $?"
    expect_in "/dev/video0: vivid (vivid, platform:vivid-000)" "$work/cameras.txt"
    expect_in "/dev/video1: vivid (vivid, platform:vivid-001)" "$work/cameras.txt"
    expect_in "  Y16   16-bit Greyscale" "$work/cameras.txt"
    expect_in "  Y16 -BE  16-bit Greyscale BE" "$work/cameras.txt"
    expect_in "    320x180 @ 1, 2, 4, 5, 10, 12.5, 15, 25, 30, 40, 50, 60 fps" "$work/cameras.txt"
    LC_ALL=C grep -q '[^ -~]' "$work/cameras.txt" && fail "the listing is not printable ASCII"
    "$rig" camera-test --device /dev/video0 --seconds 2 >"$work/ct0.txt" || fail "camera-test $?"
    expect_in "/dev/video0: 640x480 YUYV @ 25 fps (30 asked), 4 buffers" "$work/ct0.txt"
    "$rig" camera-test --device /dev/video1 --format Y16 --width 320 --height 180 \
      --seconds 2 >"$work/ct1.txt" || fail "camera-test exited $?"
    expect_in "/dev/video1: 320x180 Y16  @ 30 fps, 4 buffers" "$work/ct1.txt"
    expect_in "errors 0, reopened 0" "$work/ct1.txt"
    # config/rig.yaml as shipped, but for frames cut to 320x180 (and the start box with them).
    sed -e 's/width: 640/width: 320/; s/height: 480/height: 180/' \
      -e 's/^start_box: .*/start_box: {x: 141, y: 61, w: 40, h: 60}/' \
      "$checkout/config/rig.yaml" >"$work/kernel.yaml"
    # Every level the program writes to the chip, as the kernel saw it (raw: ENABLE is active-low).
    echo 16384 >$trace/buffer_size_kb
    echo 'get == 0' >$trace/events/gpio/gpio_value/filter
    echo 1 >$trace/events/gpio/gpio_value/enable
    base=$(sed -n 's/.*GPIOs \([0-9]*\)-.*gpio-sim.*/\1/p' /sys/kernel/debug/gpio)
    # The e-stop is pressed 2 s after homing, while the loop runs (4 s at the least).
    (home_switch && sleep 2 && pull 26 down) &
    "$rig" run --config "$work/kernel.yaml" --seconds 4 --force --stats "$work/st.json" \
      >"$work/out.txt" 2>"$work/err.txt"
    status=$?
    [ "$status" -eq 0 ] || { cat "$work/err.txt" >&2; fail "run exited $status"; }
    wait
    pull 26 up
    echo 0 >$trace/events/gpio/gpio_value/enable
    awk -v b="$base" '/gpio_value:/ {print $(NF-2) - b, $NF}' $trace/trace >"$work/writes.txt"
    cat "$work/out.txt" "$work/err.txt"
    expect_in "rig, sgt, 320x180, real time" "$work/out.txt"
    expect_in "cycles 120 in" "$work/out.txt"
    expect_in '"cycles":120' "$work/st.json"
    expect_in "HELD: e-stop input" "$work/err.txt"
    expect_in "turntable stopped: e-stop input (latched until reset)" "$work/out.txt"
    steps=$(grep -c '^17 1$' "$work/writes.txt")
    [ "$steps" -ge 50 ] || fail "$steps STEP pulses reached the chip while homing"
    grep -q '^22 0$' "$work/writes.txt" || fail "ENABLE was never asserted"
    [ "$(grep '^22 ' "$work/writes.txt" | tail -1)" = "22 1" ] || fail "ENABLE not left disabled"
    [ "$(grep '^17 ' "$work/writes.txt" | tail -1)" = "17 0" ] || fail "STEP not left low"
    [ "$(cat "$lines/sim_gpio22/value")" = 1 ] || fail "ENABLE not disabled after exit"
    echo "kernel: $steps STEP pulses, $(grep -c '^22 ' "$work/writes.txt") ENABLE writes"
    # A session recorded from the kernel's cameras.
    home_switch &
    "$rig" capture --config "$work/kernel.yaml" --seconds 2 --force --out "$work/s" \
      >"$work/out.txt" 2>"$work/err.txt"
    status=$?
    [ "$status" -eq 0 ] || { cat "$work/err.txt" >&2; fail "capture exited $status"; }
    wait
    grep -q "^recorded [1-9][0-9]* pairs to $work/s" "$work/out.txt" || fail "$(cat "$work/out.txt")"
    [ -f "$work/s/visible/00001v.png" ] && [ -f "$work/s/infrared/00001i.png" ] || fail "images"
    # A second rig: the thermal camera of a size and rate of its own, as a thermal core beside a
    # CCD (vivid's second device at 320x180 Y16 and 10 fps, the first at 640x480, 25 fps
    # granted). The session holds both bands on the CCD's grid: the thermal frames registered
    # from 320x180 onto 640x480, and one thermal frame serving the cycles within its age.
    sed -e '/^  infrared:/,/^  thermal_mapping:/{s/width: 640/width: 320/;s/height: 480/height: 180/;s/fps: 30/fps: 10/}' \
      "$checkout/config/rig.yaml" >"$work/slow.yaml"
    expect_in "    height: 180" "$work/slow.yaml"
    home_switch &
    "$rig" capture --config "$work/slow.yaml" --seconds 3 --force --out "$work/slow" \
      --stats "$work/slow.json" >"$work/out.txt" 2>"$work/err.txt"
    status=$?
    [ "$status" -eq 0 ] || { cat "$work/err.txt" >&2; fail "capture (a slower thermal camera) exited $status"; }
    wait
    cat "$work/out.txt"
    expect_in "rig, sgt, 640x480, real time" "$work/out.txt"
    expect_in "infrared_frames: 640x480 16-bit grey" "$work/slow/session.yaml"
    python3 - "$work/slow.json" "$work/slow/infrared/00001i.png" <<'PY' || fail "the thermal band"
import json, struct, sys
s = json.load(open(sys.argv[1]))
with open(sys.argv[2], "rb") as png:
    width, height = struct.unpack(">II", png.read(24)[16:24])
print("10 fps 320x180 thermal beside the 640x480 CCD: tracked", s["tracked"], "of", s["cycles"],
      "cycles, thermal reused", s["thermal_reused"], "unpaired", s["unpaired"],
      "; the session's thermal frames", width, "x", height)
assert (width, height) == (640, 480), (width, height)
assert s["tracked"] > 0, s
PY
    # rig.yaml as shipped, with the e-stop pressed: vivid grants 25 of the 30 fps asked at
    # 640x480, which is told, and the table does not home, which is told too.
    pull 26 down
    "$rig" run --config "$checkout/config/rig.yaml" --seconds 2 --force >/dev/null \
      2>"$work/err.txt" && fail "ran with the e-stop pressed"
    expect_in "/dev/video0: the driver grants 25 fps at 640x480, not the 30 asked" "$work/err.txt"
    expect_in "turntable: e-stop input while homing" "$work/err.txt"
    pull 26 up
    ;;
  run-sigint)
    "$rig" run --seconds 60 --width 320 --height 240 >"$work/out.txt" 2>/dev/null &
    pid=$!
    sleep 3
    kill -INT "$pid"
    wait "$pid" || fail "run exited $? after SIGINT"
    expect_in "simulated rig, sgt, 320x240, real time" "$work/out.txt"
    expect_in "loop lateness p50" "$work/out.txt"
    ;;
  run-rt-threads)
    # Only the loop thread gets the loop's SCHED_FIFO priority and CPU: a helper thread that
    # inherited them (a capture thread rendering at the loop's priority) would hold the loop off.
    [ "$(nproc)" -ge 2 ] || { echo "SKIPPED: one CPU, no affinity to tell apart"; exit 77; }
    printf 'loop: {rt: {fifo_priority: 80, cpu: 1}}\n' >"$work/rt.yaml"
    "$rig" run --config "$work/rt.yaml" --seconds 30 --width 320 --height 240 \
      >"$work/out.txt" 2>"$work/err.txt" &
    pid=$!
    sleep 3
    grep -q "SCHED_FIFO priority 80 refused" "$work/err.txt" && {
      kill -INT "$pid"; wait "$pid"
      echo "SKIPPED: SCHED_FIFO not permitted here (CAP_SYS_NICE)"; exit 77
    }
    threads=$(for task in /proc/"$pid"/task/*; do
      printf '%s %s %s\n' "${task##*/}" "$(awk '{print $41}' "$task/stat")" \
        "$(awk '/^Cpus_allowed_list/ {print $2}' "$task/status")"
    done)
    kill -INT "$pid"
    wait "$pid" || fail "run exited $?"
    echo "$threads" >"$work/threads.txt"
    # /proc/PID/stat's policy field: 1 is SCHED_FIFO, 0 SCHED_OTHER.
    [ "$(awk '$2 == 1' "$work/threads.txt" | wc -l)" -eq 1 ] ||
      { cat "$work/threads.txt" >&2; fail "expected one SCHED_FIFO thread"; }
    awk '$2 == 1' "$work/threads.txt" | grep -q "^$pid 1 1\$" ||
      { cat "$work/threads.txt" >&2; fail "the loop thread is not the FIFO one on CPU 1"; }
    [ "$(awk '$3 == "1"' "$work/threads.txt" | wc -l)" -eq 1 ] ||
      { cat "$work/threads.txt" >&2; fail "a helper thread inherited the loop's CPU"; }
    ;;
  loop-trace)
    "$checkout/scripts/loop-trace.sh" --rig "$rig" --out "$work/trace" -- --cycles 90 --width 320 \
      --height 240 >"$work/out.txt" 2>&1
    status=$?
    [ "$status" -eq 77 ] && { cat "$work/out.txt"; exit 77; }
    [ "$status" -eq 0 ] || { cat "$work/out.txt" >&2; fail "loop-trace exited $status"; }
    expect_in "cycles 90 in" "$work/out.txt"
    python3 - "$work/trace/report.txt" <<'PY' || fail "the report does not cover the run"
import re, sys
text = open(sys.argv[1]).read()
traced = int(re.search(r"^(\d+) cycles traced", text, re.M).group(1))
assert 85 <= traced <= 91, text
assert "late wake-ups (> 1 ms):" in text and "compute (woken to asleep again)" in text, text
PY
    ;;
  drift-while-turning)
    # A thermal camera exposing 8 ms after the CCD sees the scene moved while the table turns; the
    # drift estimate waits for calm cycles instead of reading that motion as misalignment.
    printf 'sim: {thermal_lag_ms: 8}\ncalibration: {drift_every: 10}\n' >"$work/lag.yaml"
    "$rig" run --config "$work/lag.yaml" --virtual-clock --seconds 20 --stats "$work/st.json" \
      >"$work/out.txt" 2>/dev/null || fail "run exited $?"
    expect_in "deferred while the table turned" "$work/out.txt"
    python3 - "$work/st.json" <<'PY' || fail "the deferral in --stats"
import json, sys
r = json.load(open(sys.argv[1]))["alignment_residual_px"]
assert r["deferred"] > 0 and r["estimates"] > 0, r
assert abs(r["dx"]) < 0.25 and abs(r["dy"]) < 0.25 and not r["exceeded"], r
PY
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
