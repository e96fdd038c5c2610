#!/usr/bin/env bash
# End-to-end checks of the rgbt-rig commands as a user runs them; exit 77 means skipped.
# Usage: cli_tests.sh CASE RGBT_RIG SHARED_DATA
set -uo pipefail
case_name=$1
rig=$2
data=$3
checkout=$(cd "$(dirname "$0")/../.." && pwd)  # the project's tree: config/, scripts/
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
need_data() { [ -d "$data/$1" ] || { echo "SKIPPED: shared data $1 is not in this checkout"; exit 77; }; }
expect_in() { grep -qF -- "$1" "$2" || { cat "$2" >&2; fail "expected \"$1\" in $2"; }; }

# Three generated sequences in one dataset folder.
make_dataset() {
  for seed in 1 2 3; do
    "$rig" make-sequence --out "$work/dataset/synthetic-$seed" --frames 30 --seed "$seed" >/dev/null ||
      fail "make-sequence"
  done
}


# The bytes of a session's first N frames: both images and each text file's first N lines.
frames_sum() {
  local k
  for k in $(seq 1 "$2"); do
    cat "$1/visible/$(printf %05dv.png "$k")" "$1/infrared/$(printf %05di.png "$k")"
  done | sha256sum
  for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
    head -n "$2" "$1/$f" | sha256sum
  done
}
# Every file of a folder and its bytes, the writers' lock aside.
tree_sum() { (cd "$1" && find . -type f ! -name .capture.lock | sort | xargs -r sha256sum); }
# A box file's rows as numbers, whatever their notation.
numbers() { awk -F, '{ printf "%.9g %.9g %.9g %.9g\n", $1, $2, $3, $4 }' "$1"; }
capture_sim() { "$rig" capture --virtual-clock --width 320 --height 240 "$@"; }
# Starts "$rig" with these arguments in the background, a console at any free port among them,
# and sets pid, url and token_file from its console line; the exit trap stops it.
start_with_console() {
  "$rig" "$@" >"$work/out.txt" 2>"$work/err.txt" &
  pid=$!
  for _ in $(seq 100); do grep -q "^console: " "$work/out.txt" && break; sleep 0.1; done
  line=$(grep "^console: " "$work/out.txt") || { kill "$pid"; fail "no console line"; }
  url=$(sed -E 's/^console: ([^ ]+) .*/\1/' <<<"$line")
  token_file=$(sed -E 's/.*\(token: (.*)\)$/\1/' <<<"$line")
  trap 'kill "$pid" 2>/dev/null; rm -rf "$work" "$token_file"' EXIT
}
# config_refused NAME TEXT EXPECTED: `config --check` refuses a file holding TEXT with EXPECTED.
config_refused() {
  printf '%b' "$2" >"$work/$1"
  "$rig" config --check "$work/$1" 2>"$work/err.txt" && fail "config --check took $1: $2"
  expect_in "$3" "$work/err.txt"
}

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
  track-sequence)
    "$rig" make-sequence --out "$work/seq" --frames 40 >/dev/null || fail "make-sequence"
    "$rig" track --tracker csrt-rgbt --sequence "$work/seq" --out "$work/boxes.txt" \
      --json "$work/run.json" >"$work/out.txt" || fail "track exited $?"
    [ "$(wc -l <"$work/boxes.txt")" -eq 40 ] || fail "expected 40 boxes"
    for key in '"tracker":"csrt-rgbt"' '"sequence":"seq"' '"frames":40' '"fps":' '"mean_ms":' \
      '"p99_ms":' '"mpr":' '"msr":'; do
      expect_in "$key" "$work/run.json"
    done
    ;;
  track-sgt-weights)
    # One modality-weight pair per frame in the JSON file (a single-band sequence's absent band
    # weighs 0) and one patch-weight map per frame; a tracker without weights is refused.
    "$rig" make-sequence --out "$work/seq" --frames 12 >/dev/null || fail "make-sequence"
    "$rig" track --tracker sgt --sequence "$work/seq" --json "$work/run.json" \
      --weights "$work/maps" >"$work/out.txt" || fail "track exited $?"
    python3 - "$work/run.json" <<'PY' || fail "modality_weights"
import json, sys
w = json.load(open(sys.argv[1]))["modality_weights"]
assert len(w) == 12 and all(len(p) == 2 for p in w), w
assert w[0] == [1, 1] and all(0 < v <= 1 for p in w for v in p), w
PY
    [ "$(find "$work/maps" -name '*w.png' | wc -l)" -eq 12 ] || fail "expected 12 weight maps"
    [ -s "$work/maps/00012w.png" ] || fail "empty weight map"
    ! grep -q modality_weights "$work/out.txt" || fail "per-frame weights flood stdout"
    rm -rf "$work/seq/infrared" "$work/seq/infrared.txt"
    "$rig" track --tracker sgt --sequence "$work/seq" --json "$work/ccd.json" >/dev/null ||
      fail "visible-only track exited $?"
    python3 - "$work/ccd.json" <<'PY' || fail "visible-only modality_weights"
import json, sys
w = json.load(open(sys.argv[1]))["modality_weights"]
assert all(p[1] == 0 and p[0] > 0 for p in w), w
PY
    "$rig" track --tracker csrt --sequence "$work/seq" --weights "$work/none" 2>"$work/err.txt" &&
      fail "csrt wrote weight maps"
    expect_in "learns no patch weights" "$work/err.txt"
    ;;
  track-unknown-tracker)
    "$rig" track --tracker nosuch --sequence "$work" 2>"$work/err.txt" && fail "accepted"
    expect_in "nosuch" "$work/err.txt"
    ;;
  track-dataset-shards-and-resume)
    make_dataset
    "$rig" track --tracker kcf --dataset "$work/dataset" --results "$work/results" --shard 1/2 \
      --jobs 2 2>"$work/err1.txt" || fail "shard 1/2 exited $?"
    [ -f "$work/results/synthetic-1.txt" ] && [ -f "$work/results/synthetic-3.txt" ] ||
      fail "shard 1/2 should track sequences 1 and 3"
    [ ! -e "$work/results/synthetic-2.txt" ] || fail "shard 1/2 tracked sequence 2"
    "$rig" track --tracker kcf --dataset "$work/dataset" --results "$work/results" --resume \
      2>"$work/err2.txt" || fail "resume exited $?"
    expect_in "on 1 of 3 sequences" "$work/err2.txt"
    "$rig" eval --dataset "$work/dataset" --results "kcf=$work/results" >"$work/out.txt" ||
      fail "eval exited $?"
    expect_in "kcf                      3       90" "$work/out.txt"
    ;;
  track-reset-protocol)
    make_dataset
    "$rig" track --tracker kcf-t --dataset "$work/dataset" --results "$work/reset" \
      --protocol reset 2>/dev/null || fail "track exited $?"
    head -1 "$work/reset/synthetic-1.txt" | grep -qx 1 || fail "a trajectory starts with 1"
    "$rig" eval --dataset "$work/dataset" --results "$work/reset" --json "$work/s.json" \
      >"$work/out.txt" || fail "eval exited $?"
    expect_in '"accuracy":' "$work/s.json"
    expect_in '"eao":' "$work/s.json"
    ;;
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
  capture-session)
    "$rig" capture --out "$work/s" --virtual-clock --seconds 3 --width 320 --height 240 \
      >"$work/out.txt" 2>/dev/null || fail "capture exited $?"
    expect_in "recorded 90 pairs to $work/s; dropped 0" "$work/out.txt"
    for f in visible/timestamps.txt infrared/timestamps.txt turntable.txt visible.txt infrared.txt tracker.txt; do
      [ "$(wc -l <"$work/s/$f")" -eq 90 ] || fail "$f does not have 90 lines"
    done
    # SGT's confidence (a number) and its two modality weights (each in [0, 1], not both 0 on
    # 80 or more of the 90 frames). END runs after `exit` too, so a bad line is carried there.
    awk -F, 'NF != 3 || $1 !~ /^-?[0-9]+\.[0-9]+$/ || $2 < 0 || $2 > 1 || $3 < 0 || $3 > 1 {
        bad = 1; exit } $2 + $3 > 0 { w++ }
      END { exit bad || w < 80 }' "$work/s/tracker.txt" ||
      fail "tracker.txt is not c,r_visible,r_infrared"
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
    ctl estop --token-file "$token_file" >/dev/null || fail "estop"
    sleep 0.5
    ctl status --token-file "$token_file" >"$work/status.json" || fail "status"
    expect_in '"state":"e-stop"' "$work/status.json"
    expect_in '"hold":"e-stop command"' "$work/status.json"
    ctl jog left --token-file "$token_file" 2>"$work/ctl.txt" && fail "jogged while e-stopped"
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
  calibrate-sim)
    # The simulated thermal camera sits 2.4 px right and 1 px up of the CCD.
    printf 'sim: {misalign_x_px: 2.4, misalign_y_px: -1}\n' >"$work/mis.yaml"
    "$rig" calibrate --config "$work/mis.yaml" --virtual-clock --out "$work/c1.yaml" \
      --json "$work/c1.json" >"$work/out.txt" || fail "calibrate exited $?"
    expect_in "translation from 1 target position(s)" "$work/out.txt"
    python3 - "$work/c1.json" <<'PY' || fail "calibrate's JSON"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["model"] == "translation", c
assert abs(c["dx"] + 2.4) < 0.05 and abs(c["dy"] - 1.0) < 0.05, c
assert len(c["matrix"]) == 2 and len(c["points"]) == 1 and c["rms_px"] < 0.01, c
PY
    "$rig" calibrate --config "$work/mis.yaml" --virtual-clock --sweep=-8,0,8 \
      --out "$work/c3.yaml" >"$work/out.txt" || fail "calibrate --sweep exited $?"
    expect_in "similarity from 3 target position(s)" "$work/out.txt"
    expect_in "model: similarity" "$work/c3.yaml"
    # Uncalibrated, it refuses; calibrated, it registers the thermal frames and the residual the
    # loop watches is small.
    "$rig" run --config "$work/mis.yaml" --virtual-clock --seconds 2 >/dev/null 2>"$work/err.txt" &&
      fail "tracked a misaligned rig with no calibration"
    expect_in "no calibration" "$work/err.txt"
    expect_in "rgbt-rig calibrate --config $work/mis.yaml --out CALIB.yaml" "$work/err.txt"
    printf 'sim: {misalign_x_px: 2.4, misalign_y_px: -1}\ncalibration: {file: %s, drift_every: 30}\n' \
      "$work/c1.yaml" >"$work/cal.yaml"
    "$rig" run --config "$work/cal.yaml" --virtual-clock --seconds 4 --check-calibration \
      --stats "$work/st.json" >"$work/out.txt" 2>&1 || fail "the calibrated run exited $?"
    python3 - "$work/st.json" <<'PY' || fail "the residual after registration"
import json, sys
r = json.load(open(sys.argv[1]))["alignment_residual_px"]
assert abs(r["dx"]) < 0.3 and abs(r["dy"]) < 0.3 and r["estimates"] >= 3 and not r["exceeded"], r
PY
    # The thermal camera knocked 2 px further: the check at start-up refuses, giving both offsets.
    printf 'sim: {misalign_x_px: 4.4, misalign_y_px: -1}\ncalibration: {file: %s, drift_every: 30}\n' \
      "$work/c1.yaml" >"$work/moved.yaml"
    "$rig" capture --config "$work/moved.yaml" --virtual-clock --seconds 2 --check-calibration \
      --out "$work/refused" >/dev/null 2>"$work/err.txt" && fail "tracked a rig whose alignment moved"
    expect_in "stored offset (-2.40, +1.00) px, measured now (-4.40, +1.00) px" "$work/err.txt"
    [ -e "$work/refused" ] && fail "a refused capture left a session"
    "$rig" capture --config "$work/moved.yaml" --virtual-clock --seconds 3 --check-calibration \
      --force --out "$work/forced" >"$work/out.txt" 2>"$work/err.txt" || fail "--force exited $?"
    expect_in "forced: true" "$work/forced/session.yaml"
    expect_in "measured now (-4.40, +1.00) px" "$work/forced/session.yaml"
    expect_in "DRIFTED" "$work/err.txt"
    ;;
  calibrate-offline)
    # Collimator images drawn here: a spot at two positions, four frames each, the thermal one
    # offset by (-1.7, +0.6) px from the CCD's.
    python3 - "$work" <<'PY' || fail "drawing the target images"
import math, os, random, sys
work = sys.argv[1]
def spot(path, cx, cy, spots=1, w=160, h=120, level=40.0, peak=150.0):
    random.seed(path)
    pixels = bytearray()
    for y in range(h):
        for x in range(w):
            v = level + random.gauss(0, 2)
            for k in range(spots):
                v += peak * math.exp(-((x - cx - 60 * k) ** 2 + (y - cy) ** 2) / (2 * 1.6 ** 2))
            pixels.append(max(0, min(255, round(v))))
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + bytes(pixels))
for band in ("v", "i", "flat", "two"):
    os.makedirs(f"{work}/{band}", exist_ok=True)
n = 0
for cx, cy in ((50.3, 40.8), (110.6, 70.2)):
    for frame in range(4):
        n += 1
        spot(f"{work}/v/{n:03d}.pgm", cx, cy)
        spot(f"{work}/i/{n:03d}.pgm", cx + 1.7, cy - 0.6)
spot(f"{work}/flat/001.pgm", 0, 0, spots=0)
spot(f"{work}/two/001.pgm", 40, 60, spots=2)
spot(f"{work}/small.pgm", 40, 40, w=100, h=80)
PY
    "$rig" calibrate --visible "$work/v" --infrared "$work/i" --out "$work/c.yaml" \
      --json "$work/c.json" --visible-camera ccd --infrared-camera lwir >"$work/out.txt" ||
      fail "offline calibrate exited $?"
    expect_in "translation from 2 target position(s)" "$work/out.txt"
    expect_in "4 frames" "$work/out.txt"
    expect_in 'infrared_camera: "lwir"' "$work/c.yaml"
    python3 - "$work/c.json" <<'PY' || fail "the offline calibration"
import json, sys
c = json.load(open(sys.argv[1]))
assert abs(c["dx"] + 1.7) < 0.05 and abs(c["dy"] - 0.6) < 0.05, c
PY
    cp "$work/v/001.pgm" "$work/flat/002.pgm"
    "$rig" calibrate --visible "$work/v" --infrared "$work/flat" --out "$work/x.yaml" \
      2>"$work/err.txt" && fail "calibrated from unequal folders"
    expect_in "holds 8 images but $work/flat 2" "$work/err.txt"
    rm "$work/flat/002.pgm"
    cp "$work/v/001.pgm" "$work/one.pgm"
    mkdir "$work/one" && cp "$work/v/001.pgm" "$work/one/"
    "$rig" calibrate --visible "$work/one" --infrared "$work/flat" --out "$work/x.yaml" \
      2>"$work/err.txt" && fail "calibrated without a thermal target"
    expect_in "$work/flat/001.pgm: no target" "$work/err.txt"
    "$rig" calibrate --visible "$work/one" --infrared "$work/two" --out "$work/x.yaml" \
      2>"$work/err.txt" && fail "calibrated with two targets in view"
    expect_in "$work/two/001.pgm: 2 targets, at (40.0, 60.0) and (100.0, 60.0)" "$work/err.txt"
    # The bands may differ in size (a thermal core beside a CCD); one band's images may not.
    mkdir "$work/small" && cp "$work/small.pgm" "$work/small/001.pgm"
    "$rig" calibrate --visible "$work/one" --infrared "$work/small" --out "$work/sizes.yaml" \
      --json "$work/sizes.json" >/dev/null || fail "refused bands of two sizes"
    python3 - "$work/sizes.json" <<'PY' || fail "the two bands' sizes"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["size"] == [160, 120] and c["thermal_size"] == [100, 80] and c["scale"] == 1, c
PY
    expect_in "thermal_size: [100, 80]" "$work/sizes.yaml"
    mkdir "$work/mixed" && cp "$work/v/001.pgm" "$work/mixed/001.pgm" &&
      cp "$work/small.pgm" "$work/mixed/002.pgm"
    "$rig" calibrate --visible "$work/mixed" --infrared "$work/mixed" --out "$work/x.yaml" \
      2>"$work/err.txt" && fail "calibrated across two frame sizes in one band"
    expect_in "$work/mixed/002.pgm is 100x80, another size than the images before it (160x120)" \
      "$work/err.txt"
    [ -e "$work/x.yaml" ] && fail "a refused calibration was written"
    sed 's/^matrix: .*/matrix: [[1, 0, 2], [0, 1]]/' "$work/c.yaml" >"$work/bad.yaml"
    line=$(grep -n '^matrix:' "$work/bad.yaml" | cut -d: -f1)
    printf 'calibration: {file: %s}\n' "$work/bad.yaml" >"$work/uses-bad.yaml"
    "$rig" run --config "$work/uses-bad.yaml" --virtual-clock --seconds 1 2>"$work/err.txt" &&
      fail "ran with a malformed calibration"
    expect_in "bad.yaml:$line: matrix: expected [[a, b, tx], [c, d, ty]]" "$work/err.txt"
    ;;
  align-pair)
    need_data roadscene
    v="$data/roadscene/visible/FLIR_04269.jpg"
    "$rig" align --visible "$v" --infrared "$data/roadscene/infrared/FLIR_04269.jpg" \
      --json "$work/a.json" >"$work/out.txt" || fail "align exited $?"
    expect_in "(maps infrared onto visible)" "$work/out.txt"
    python3 - "$work/a.json" <<'PY' || fail "align's JSON"
import json, sys
a = json.load(open(sys.argv[1]))
assert set(a) == {"dx", "dy", "confidence"} and abs(a["dx"]) < 2 and abs(a["dy"]) < 2, a
assert a["confidence"] > 0.2, a
PY
    python3 - "$work" <<'PY'
import sys
for name, w, h in (("flat", 500, 329), ("small", 64, 48)):
    with open(f"{sys.argv[1]}/{name}.pgm", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + bytes([90]) * (w * h))
PY
    "$rig" align --visible "$v" --infrared "$work/small.pgm" 2>"$work/err.txt" &&
      fail "aligned two sizes"
    expect_in "is 64x48: align compares pairs of one size" "$work/err.txt"
    "$rig" align --visible "$work/flat.pgm" --infrared "$work/flat.pgm" --json "$work/f.json" \
      2>"$work/err.txt" && fail "aligned two flat images"
    expect_in "no estimate: no structure in the visible frame" "$work/err.txt"
    [ -e "$work/f.json" ] && fail "wrote a number for no estimate"
    ;;
  package-deb)
    # The .deb from a build of its own (Release, /usr and /etc), its contents and control files;
    # then a prefix install from the build under test.
    RGBT_PACKAGE_BUILD="$work/build" "$checkout/scripts/package.sh" >"$work/out.txt" 2>&1 ||
      { tail -20 "$work/out.txt" >&2; fail "package.sh exited"; }
    deb=$(ls "$work"/build/rgbt-rig_*_"$(dpkg --print-architecture)".deb) || fail "no .deb"
    dpkg-deb -c "$deb" >"$work/contents.txt"
    for file in ./usr/bin/rgbt-rig ./etc/rgbt-rig/rig.yaml ./etc/rgbt-rig/sim.yaml \
      ./usr/lib/systemd/system/rgbt-rig.service ./usr/lib/udev/rules.d/60-rgbt-rig.rules \
      ./usr/share/doc/rgbt-rig/calibration.md ./usr/share/rgbt-rig/cameras/lepton35-purethermal.yaml; do
      expect_in "$file" "$work/contents.txt"
    done
    for profile in "$checkout"/config/cameras/*.yaml; do
      expect_in "./usr/share/rgbt-rig/cameras/$(basename "$profile")" "$work/contents.txt"
    done
    dpkg-deb -I "$deb" >"$work/info.txt"
    expect_in "Package: rgbt-rig" "$work/info.txt"
    expect_in "adduser" "$work/info.txt"
    expect_in "libgpiod2" "$work/info.txt"
    expect_in "libopencv-core406" "$work/info.txt"
    dpkg-deb -e "$deb" "$work/control"
    expect_in "/etc/rgbt-rig/rig.yaml" "$work/control/conffiles"
    [ -x "$work/control/postinst" ] || fail "postinst is not executable"
    expect_in 'GROUP="rgbt"' "$checkout/config/60-rgbt-rig.rules"
    dpkg-deb -x "$deb" "$work/unpacked"
    "$work/unpacked/usr/bin/rgbt-rig" config --check "$work/unpacked/etc/rgbt-rig/rig.yaml" \
      >"$work/out.txt" || fail "the packaged binary refused the packaged rig.yaml"
    "$work/unpacked/usr/bin/rgbt-rig" config --check \
      "$work/unpacked/usr/share/rgbt-rig/cameras/boson640.yaml" >"$work/out.txt" ||
      fail "the packaged binary refused the packaged Boson 640 profile"
    cmake --install "$(dirname "$rig")/.." --prefix "$work/prefix" >/dev/null || fail "cmake --install"
    for file in bin/rgbt-rig etc/rgbt-rig/rig.yaml lib/systemd/system/rgbt-rig.service \
      lib/udev/rules.d/60-rgbt-rig.rules; do
      [ -e "$work/prefix/$file" ] || fail "cmake --install left out $file"
    done
    "$work/prefix/bin/rgbt-rig" --version >/dev/null || fail "the installed binary does not run"
    if [ -d /run/systemd/system ] && [ "$(id -u)" -eq 0 ]; then
      # The unit as packaged, but on the simulated rig: this machine has no rig hardware.
      dpkg -i "$deb" >/dev/null || fail "dpkg -i"
      dropin=/run/systemd/system/rgbt-rig.service.d
      mkdir -p "$dropin"
      printf '[Service]\nExecStart=\nExecStart=/usr/bin/rgbt-rig run --seconds 0\n' >"$dropin/sim.conf"
      systemctl daemon-reload
      systemctl start rgbt-rig.service || fail "systemctl start"
      sleep 3
      systemctl is-active --quiet rgbt-rig.service || fail "the service is not active"
      systemctl stop rgbt-rig.service || fail "systemctl stop"
      rm -r "$dropin"
      dpkg -r rgbt-rig >/dev/null || fail "dpkg -r"
    else
      echo "systemd is not running here: the service was not started and stopped"
    fi
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
