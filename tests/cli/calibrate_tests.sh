#!/usr/bin/env bash
# End-to-end checks of `rgbt-rig calibrate` and `align` as a user runs them; exit 77 means skipped.
# Usage: calibrate_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: calibrate-*, align-pair
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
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
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
