#!/usr/bin/env bash
# Checks that each source folder includes only the folders below it (docs/architecture.md), so
# no include circle can come back.
# Usage: tests/include_rules.sh [REPO_ROOT]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"

# A folder may always include itself; the tests may include everything.
declare -A allowed=(
  [app]="eval tracker calibration drivers rt base"
  [eval]="tracker base"
  [tracker]="base"
  [drivers]="base rt"
  [calibration]="base"
  [rt]=""
  [base]=""
)

status=0
for folder in "${!allowed[@]}"; do
  # file:line:#include "top/..." for every project include in the folder's sources.
  while IFS= read -r hit; do
    file=${hit%%:*}
    target=$(sed -E 's/.*#[[:space:]]*include[[:space:]]*"([^/"]+)\/.*/\1/' <<<"$hit")
    [ "$target" = "$folder" ] && continue
    if [[ " ${allowed[$folder]} " != *" $target "* ]]; then
      echo "${hit%%:#*}: $folder/ may not include $target/ (it may include: ${allowed[$folder]:-nothing})"
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^/"]+/' "$folder" \
             --include='*.cpp' --include='*.h' || true)
done
[ $status -eq 0 ] && echo "include rules: every folder includes only what docs/architecture.md allows"
exit $status
