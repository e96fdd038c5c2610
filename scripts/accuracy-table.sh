#!/usr/bin/env bash
# Prints the accuracy tables of docs/figures.md: MPR/MSR of SGT, its ablations and the CSRT
# baselines on every real sequence of ../shared/data (Release build), then each tracker's mean.
# Usage: scripts/accuracy-table.sh [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
rig=build/release/app/rgbt-rig
[ -x "$rig" ] || { cmake --preset release >/dev/null && cmake --build --preset release >/dev/null; }
trackers=(sgt sgt-seed-weights sgt-equal-bands sgt-no-gate sgt-no-motion sgt-whole-solves sgt-pyramid sgt-unchecked-scale csrt
  csrt-rgbt)
sequences=(sequences/vot15_car1 tno/tno_duine tno/tno_tree sequences/tir_crowd
  sequences/dtb70_surfing06 sequences/uav_wakeboard3 sequences/otb_human3
  sequences/otb_bird2 sequences/uav_building5)
# csrt runs as csrt-t on a thermal-only sequence.
# SGT's own parameters were chosen on these (docs/sgt.md): their figures are in-sample. The
# scale-change cost on the first three, the patch and modality weights' rules on the last two.
tuning=" vot15_car1 tno_duine tno_tree otb_bird2 uav_building5 "

# The precision and success keys of the protocol the sequence is scored by (RGBT234: mpr, msr;
# a thermal-only sequence is scored as LasHeR: pr, sr).
field() { sed -n "s/.*\"m\\{0,1\\}$1\":\\([0-9.eE+-]*\\).*/\\1/p"; }

add() { awk -v a="$1" -v b="$2" 'BEGIN { print a + b }'; }
divide() { awk -v a="$1" -v b="$2" 'BEGIN { print a / b }'; }

declare -A sum_p sum_s held_p held_s
held=0
echo "| sequence | $(printf '%s | ' "${trackers[@]}")"
echo "|---|$(printf -- '---|%.0s' "${trackers[@]}")"
for sequence in "${sequences[@]}"; do
  name=$(basename "$sequence")
  [ -d "$data/$sequence" ] || { echo "| $name (absent from $data) |"; continue; }
  label=$name
  in_sample=0
  [[ $tuning == *" $name "* ]] && label="$name (in-sample)" && in_sample=1
  [ "$in_sample" -eq 1 ] || held=$((held + 1))
  row="| $label |"
  for tracker in "${trackers[@]}"; do
    # A thermal-only sequence has no visible band for csrt: its thermal twin stands in.
    run=$tracker
    [ "$tracker" = csrt ] && [ ! -d "$data/$sequence/visible" ] && run=csrt-t
    json=$("$rig" track --tracker "$run" --sequence "$data/$sequence")
    p=$(field pr <<<"$json")
    s=$(field sr <<<"$json")
    row+=$(printf ' %.3f / %.3f |' "$p" "$s")
    sum_p[$tracker]=$(add "${sum_p[$tracker]:-0}" "$p")
    sum_s[$tracker]=$(add "${sum_s[$tracker]:-0}" "$s")
    if [ "$in_sample" -eq 0 ]; then
      held_p[$tracker]=$(add "${held_p[$tracker]:-0}" "$p")
      held_s[$tracker]=$(add "${held_s[$tracker]:-0}" "$s")
    fi
  done
  echo "$row"
done
row="| mean of ${#sequences[@]} |"
for tracker in "${trackers[@]}"; do
  row+=$(printf ' %.3f / %.3f |' "$(divide "${sum_p[$tracker]}" "${#sequences[@]}")" \
    "$(divide "${sum_s[$tracker]}" "${#sequences[@]}")")
done
echo "$row"
row="| mean of the $held held out |"
for tracker in "${trackers[@]}"; do
  row+=$(printf ' %.3f / %.3f |' "$(divide "${held_p[$tracker]}" "$held")" \
    "$(divide "${held_s[$tracker]}" "$held")")
done
echo "$row"
