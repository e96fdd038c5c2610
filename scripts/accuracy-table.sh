#!/usr/bin/env bash
# Prints docs/figures.md's accuracy table: MPR/MSR and fps of SGT and the baselines on every sequence
# of ../shared/data (Release build). Usage: scripts/accuracy-table.sh [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
rig=build/release/app/rgbt-rig
[ -x "$rig" ] || { cmake --preset release >/dev/null && cmake --build --preset release >/dev/null; }
trackers=(sgt csrt csrt-rgbt kcf kcf-rgbt)
sequences=(sequences/vot15_car1 tno/tno_duine tno/tno_tree)

field() { sed -n "s/.*\"$1\":\([0-9.eE+-]*\).*/\1/p"; }

echo "| sequence | tracker | MPR | MSR | fps |"
echo "|---|---|---|---|---|"
for sequence in "${sequences[@]}"; do
  [ -d "$data/$sequence" ] || { echo "| $sequence | (absent from $data) | | | |"; continue; }
  for tracker in "${trackers[@]}"; do
    json=$("$rig" track --tracker "$tracker" --sequence "$data/$sequence")
    printf '| %s | %s | %.3f | %.3f | %.0f |\n' "$(basename "$sequence")" "$tracker" \
      "$(field mpr <<<"$json")" "$(field msr <<<"$json")" "$(field fps <<<"$json")"
  done
done
