#!/usr/bin/env bash
# The long-term development set (docs/figures.md): ten sequences cut out of the shared real
# sequences and generated RGB-T ones with `rgbt-rig cut-sequence`, then SGT against the CSRT peer
# (CSRT on the band there is, csrt-rgbt on two) on them, scored by `rgbt-rig eval` (long-term precision, recall, F and re-acquisition delays).
#   scripts/long-term-set.sh [OUT]   (OUT: build/long-term; RGBT_RIG: the binary, RGBT_DATA: the data)
set -euo pipefail
cd "$(dirname "$0")/.."
rig="${RGBT_RIG:-build/dev/app/rgbt-rig}"
data="${RGBT_DATA:-../shared/data}"
out="${1:-build/long-term}"
if [[ ! -d "$data/sequences" ]]; then
  echo "SKIPPED: no shared data at $data" >&2
  exit 77
fi
rm -rf "$out"
mkdir -p "$out/generated"

# SET SOURCE KIND FROM FRAMES: one cut into $out/SET/NAME.
cut() {
  local set=$1 source=$2 kind=$3 from=$4 frames=$5
  "$rig" cut-sequence --sequence "$source" --out "$out/$set/$(basename "$source")-$kind" \
    --cut "$kind" --from "$from" --frames "$frames" >/dev/null
}
for seed in 3 5 7; do
  "$rig" make-sequence --out "$out/generated/g$seed" --frames 150 --seed "$seed" >/dev/null
done
# The CCD's band only, and the thermal camera's only (a crowd, the other people left in view).
# Covered or out of view for about a second.
cut ccd "$data/sequences/vot15_car1" exit 200 30
cut ccd "$data/sequences/otb_bird2" occlusion 40 30
cut ccd "$data/sequences/uav_building5" occlusion 60 30
cut ccd "$data/sequences/uav_wakeboard3" exit 120 30
cut ccd "$data/sequences/dtb70_surfing06" occlusion 30 30
cut thermal "$data/sequences/tir_crowd" exit 20 30
# Two bands, cut alike.
cut rgbt "$data/tno/tno_duine" occlusion 8 6
cut rgbt "$out/generated/g3" occlusion 50 30
cut rgbt "$out/generated/g5" exit 50 30
cut rgbt "$out/generated/g7" occlusion 80 30
# The thermal-only set in LasHeR's layout (a shared init.txt per sequence): the RGBT234 layout
# asks for visible.txt.
rm "$out"/thermal/*/infrared.txt

score() {
  local set=$1 peer=$2
  for tracker in sgt "$peer"; do
    "$rig" track --dataset "$out/$set" --tracker "$tracker" --results "$out/results/$set/$tracker" >/dev/null
  done
  "$rig" eval --dataset "$out/$set" --results "sgt=$out/results/$set/sgt" \
    "$peer=$out/results/$set/$peer" --json "$out/$set.json"
}
score ccd csrt
score thermal csrt-t
score rgbt csrt-rgbt
