#!/usr/bin/env bash
# Checks that each room (a source folder, or a sub-folder with rules of its own) includes only the
# rooms below it (docs/architecture.md), so no include circle can come back.
# Usage: tests/include_rules.sh [REPO_ROOT]    check the tree
#        tests/include_rules.sh --self-test    plant upward includes in a copy and expect refusals
set -euo pipefail

# What each room may include besides itself: a room, or one header of a room (a room may expose
# only part of itself upward). A file belongs to the longest room its path starts with.
declare -A allowed=(
  [app]="operator rig eval tracker calibration drivers rt base"
  [rig]="tracker calibration drivers rt base"
  [operator/http]="tracker rt base"
  [operator/console]="operator/http rig/cycle_topic.h rig/loop_command.h rig/rig_controls.h eval tracker rt base"
  [operator/annotation]="operator/http rig/session_folder.h eval tracker rt base"
  [eval]="tracker rt base"
  [tracker]="tracker/sgt tracker/baselines base"
  [tracker/sgt]="tracker/tracker.h tracker/track_state.h tracker/box.h base"
  [tracker/baselines]="tracker/tracker.h tracker/track_state.h tracker/box.h base"
  [drivers/camera]="rt base"
  [drivers/gpio]="rt base"
  [drivers/turntable]="drivers/gpio rt base"
  [drivers/sim]="drivers/camera drivers/gpio drivers/turntable rt base"
  [calibration]="base"
  [rt]=""
  [base]=""
)

# The drivers' backends: only drivers/ itself includes them (the tests aside); every other room
# opens cameras and lines through drivers/camera/open_camera.h and drivers/gpio/open_gpio.h.
internal_headers="drivers/camera/v4l2_camera.h drivers/camera/v4l2_io.h drivers/camera/fake_v4l2_io.h
  drivers/camera/v4l2_devices.h drivers/gpio/libgpiod_lines.h"

# The kernel's and libgpiod's own headers: only the backends' sources include them, so the rig's
# vocabulary (pixel formats, lines) stays apart from V4L2's and libgpiod's.
system_headers="linux/videodev2.h gpiod.h"
backend_sources="drivers/camera/v4l2_camera.cpp drivers/camera/v4l2_devices.cpp
  drivers/camera/fake_v4l2_io.cpp drivers/gpio/libgpiod_v1_lines.cpp drivers/gpio/libgpiod_v2_lines.cpp"

# The room a path (a file's, or an included header's) belongs to; empty when none.
room_of() {
  local path=$1 room="" key
  for key in "${!allowed[@]}"; do
    if [[ "$path" == "$key/"* && ${#key} -gt ${#room} ]]; then room=$key; fi
  done
  echo "$room"
}

# Whether room `from` may include `header`, of room `to`: the room, a room above it ("drivers"
# for drivers/gpio), or the header itself is listed.
may_include() {
  local entry
  for entry in ${allowed[$1]}; do
    if [[ "$2" == "$entry" || "$2" == "$entry/"* || "$3" == "$entry" ]]; then return 0; fi
  done
  return 1
}

check_tree() {
  cd "$1"
  local status=0 hit file header from to
  local tops
  tops=$(printf '%s\n' "${!allowed[@]}" | cut -d/ -f1 | sort -u)
  # file:line:#include "top/..." for every project include in the rooms' sources.
  while IFS= read -r hit; do
    file=${hit%%:*}
    header=$(sed -E 's/.*#[[:space:]]*include[[:space:]]*"([^"]+)".*/\1/' <<<"$hit")
    from=$(room_of "$file")
    to=$(room_of "$header")
    if [[ " $(echo $internal_headers) " == *" $header "* && "$from" != drivers* ]]; then
      echo "${hit%%:#*}: $from/ may not include $header: a driver backend (open it through drivers/*/open_*.h)"
      status=1
      continue
    fi
    [ -z "$from" ] || [ -z "$to" ] || [ "$from" = "$to" ] && continue
    if ! may_include "$from" "$to" "$header"; then
      echo "${hit%%:#*}: $from/ may not include $header (it may include: ${allowed[$from]:-nothing})"
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^/"]+/' $tops \
             --include='*.cpp' --include='*.h' || true)
  # file:line:#include <linux/videodev2.h> and the like, outside the backends.
  local system
  for system in $system_headers; do
    while IFS= read -r hit; do
      file=${hit%%:*}
      [[ " $(echo $backend_sources) " == *" $file "* ]] && continue
      echo "${hit%%:#*}: only a driver backend includes <$system> ($(echo $backend_sources))"
      status=1
    done < <(grep -rnE "^[[:space:]]*#[[:space:]]*include[[:space:]]*<$system>" $tops \
               --include='*.cpp' --include='*.h' || true)
  done
  [ $status -eq 0 ] && echo "include rules: every room includes only what docs/architecture.md allows"
  return $status
}

# Each planted include must be refused, naming its file: the check can fail.
self_test() {
  local source copy out failed=0
  source=$(cd "$(dirname "$0")/.." && pwd)
  copy=$(mktemp -d)
  trap 'rm -rf "$copy"' RETURN
  for top in $(printf '%s\n' "${!allowed[@]}" | cut -d/ -f1 | sort -u); do
    cp -r "$source/$top" "$copy/"
  done
  check_tree "$copy" >/dev/null || { echo "self-test: the tree as it is fails"; return 1; }
  local -A planted=(
    [rig/planted.cpp]='#include "app/commands.h"'                         # a room upward
    [operator/annotation/planted.cpp]='#include "operator/console/console.h"'  # a sibling
    [operator/console/planted.cpp]='#include "rig/rig_loop.h"'              # beyond the topic
    [drivers/gpio/planted.cpp]='#include "drivers/turntable/turntable.h"'   # a sub-folder up
    [app/planted.cpp]='#include "drivers/camera/v4l2_camera.h"'             # a driver backend
    [drivers/camera/planted.cpp]='#include <linux/videodev2.h>'            # the kernel's header
  )
  for file in "${!planted[@]}"; do
    echo "${planted[$file]}" >"$copy/$file"
    if out=$(check_tree "$copy"); then
      echo "self-test: $file (${planted[$file]}) was not refused"
      failed=1
    elif [[ "$out" != *"$file:1:"* ]]; then
      echo "self-test: the refusal does not name $file: $out"
      failed=1
    fi
    rm "$copy/$file"
  done
  [ $failed -eq 0 ] && echo "include rules self-test: ${#planted[@]} planted includes refused"
  return $failed
}

if [ "${1:-}" = "--self-test" ]; then
  self_test
else
  check_tree "${1:-$(dirname "$0")/..}"
fi
