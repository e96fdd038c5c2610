#!/usr/bin/env bash
# Counts SGT's instructions per frame on x86-64 (callgrind) and on the boards under qemu-user (its
# execution log), so that a change that slows the board shows without a board; prints the table.
# Usage: scripts/instructions-per-frame.sh [--frames N1,N2] [--build-root DIR] [--json FILE]
#          [x86-64|aarch64|armhf|all]...       (exit 77: the packages could not be installed)
# Per frame = (count(N2 updates) - count(N1 updates)) / (N2 - N1): start-up and init cancel.
set -euo pipefail
shopt -s inherit_errexit  # a failed count inside $(...) stops the script too
cd "$(dirname "$0")/.."
first=2 last=6 root=build json= boards=()
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) IFS=, read -r first last <<<"$2"; shift 2 ;;
    --build-root) root=$2; shift 2 ;;
    --json) json=$2; shift 2 ;;
    all) boards+=(x86-64 aarch64 armhf); shift ;;
    x86-64 | aarch64 | armhf) boards+=("$1"); shift ;;
    *) echo "instructions-per-frame: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ ${#boards[@]} -gt 0 ] || boards=(x86-64 aarch64 armhf)
if ! [[ "$first" =~ ^[0-9]+$ && "$last" =~ ^[0-9]+$ ]] || [ "$last" -le "$first" ]; then
  echo "instructions-per-frame: --frames N1,N2 needs whole numbers N1 < N2" >&2
  exit 2
fi

packages=(cmake ninja-build g++ libeigen3-dev libopencv-core-dev libopencv-imgproc-dev libgtest-dev)
for board in "${boards[@]}"; do
  case "$board" in
    x86-64) packages+=(valgrind) ;;
    aarch64) packages+=(g++-aarch64-linux-gnu qemu-user-static libopencv-core-dev:arm64
                        libopencv-imgproc-dev:arm64 libgtest-dev:arm64) ;;
    armhf) packages+=(g++-arm-linux-gnueabihf qemu-user-static libopencv-core-dev:armhf
                      libopencv-imgproc-dev:armhf libgtest-dev:armhf) ;;
  esac
done
source scripts/packages.sh
mapfile -t missing < <(missing_packages "${packages[@]}")
if [ ${#missing[@]} -gt 0 ]; then
  echo "instructions-per-frame: installing ${missing[*]}" >&2
  installed=true
  for arch in $(printf '%s\n' "${missing[@]}" | sed -n 's/.*://p' | sort -u); do
    as_root dpkg --add-architecture "$arch" || installed=false
  done
  if ! { $installed && install_packages "${missing[@]}"; }; then
    echo "SKIPPED: instructions-per-frame: could not install ${missing[*]} (no Debian archive?)"
    exit 77
  fi
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Builds rgbt_sgt_frames for a board in a tree of its own: Release, the board core only, as
# cross-test.sh builds it, so every board runs the same code through the same compiler options.
build_frames() {
  local board=$1 tree=$root/insn-$1 toolchain=()
  case "$board" in
    aarch64) toolchain=(-DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake) ;;
    armhf) toolchain=(-DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake) ;;
  esac
  cmake -S . -B "$tree" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRGBT_BUILD_RIG=OFF \
    "${toolchain[@]}" >"$work/configure.txt" 2>&1 || { cat "$work/configure.txt" >&2; return 1; }
  cmake --build "$tree" -j2 --target rgbt_sgt_frames >"$work/build.txt" ||
    { tail -30 "$work/build.txt" >&2; return 1; }
  echo "$tree/tests/rgbt_sgt_frames"
}

# Prints the instructions one run executes; the program's own line goes to $work/out.txt.
count_x86() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" >"$work/out.txt" 2>"$work/vg.txt" ||
    { cat "$work/vg.txt" >&2; return 1; }
  sed -n 's/.*Collected : //p' "$work/vg.txt"
}

# qemu-user's in_asm log lists each translated block's instructions once, its exec log each
# block run (nochain: every run, not only those entered from outside a chain); the sum over runs
# of each block's length is every guest instruction executed. The log would grow by about 1 GB per
# 100 million instructions, so it streams through a FIFO into the counter instead of to disk.
count_qemu() {
  local qemu=$1 counter
  shift
  rm -f "$work/exec.fifo"
  mkfifo "$work/exec.fifo"
  awk '
    /^IN:/ { in_block = 1; n = 0; next }
    in_block && /^0x[0-9a-f]+:/ {
      if (n == 0) { pc = substr($1, 3, length($1) - 3); sub(/^0+/, "", pc) }
      n++
      next
    }
    in_block { length_at[pc] = n; in_block = 0 }
    /^Trace / {
      split($4, field, "/"); pc_run = field[2]; sub(/^0+/, "", pc_run)
      if (!(pc_run in length_at)) unknown++
      total += length_at[pc_run]
    }
    END {
      if (unknown) { print "blocks run but never listed: " unknown > "/dev/stderr"; exit 1 }
      printf "%.0f\n", total
    }' "$work/exec.fifo" >"$work/count.txt" &
  counter=$!
  "$qemu" -d in_asm,exec,nochain -D "$work/exec.fifo" "$@" >"$work/out.txt" ||
    { wait "$counter" || true; return 1; }
  wait "$counter"
  cat "$work/count.txt"
}

declare -A per_frame checksum how
for board in "${boards[@]}"; do
  program=$(build_frames "$board")
  counts=()
  for frames in "$first" "$last"; do
    case "$board" in
      x86-64) counts+=("$(count_x86 "$program" "$frames")") ;;
      aarch64) counts+=("$(count_qemu qemu-aarch64-static "$program" "$frames")") ;;
      armhf) counts+=("$(count_qemu qemu-arm-static "$program" "$frames")") ;;
    esac
  done
  per_frame[$board]=$(((counts[1] - counts[0]) / (last - first)))
  checksum[$board]=$(awk '{ print $4 }' "$work/out.txt")
  case "$board" in
    x86-64) how[$board]="valgrind --tool=callgrind $program N" ;;
    aarch64) how[$board]="qemu-aarch64-static -d in_asm,exec,nochain $program N" ;;
    armhf) how[$board]="qemu-arm-static -d in_asm,exec,nochain $program N" ;;
  esac
  [ "${per_frame[$board]}" -gt 0 ] ||
    { echo "instructions-per-frame: $board counted ${per_frame[$board]} per frame" >&2; exit 1; }
done

ratio() {
  if [ -n "${per_frame[x86-64]:-}" ]; then
    awk -v a="${per_frame[$1]}" -v b="${per_frame[x86-64]}" 'BEGIN { printf "%.2f", a / b }'
  else
    echo "-"
  fi
}

echo "| board | instructions per frame (millions) | ratio to x86-64 | frames counted | command |"
echo "|---|---:|---:|---|---|"
counted=$((first + 1))-$last
[ $((first + 1)) -lt "$last" ] || counted=$last
for board in "${boards[@]}"; do
  millions=$(awk -v n="${per_frame[$board]}" 'BEGIN { printf "%.1f", n / 1e6 }')
  echo "| $board | $millions | $(ratio "$board") | $counted | \`${how[$board]}\` |"
done

if [ -n "$json" ]; then
  {
    echo "{\"frames\": [$first, $last], \"boards\": ["
    separator=""
    for board in "${boards[@]}"; do
      printf '%s  {"board": "%s", "instructions_per_frame": %s, "boxes_checksum": "%s"}' \
        "$separator" "$board" "${per_frame[$board]}" "${checksum[$board]}"
      separator=$',\n'
    done
    printf '\n]}\n'
  } >"$json"
fi

# Every board tracks the same frames, so every board must find the same boxes, to the bit.
distinct=$(printf '%s\n' "${checksum[@]}" | sort -u | wc -l)
if [ "$distinct" -ne 1 ]; then
  echo "instructions-per-frame: the boxes differ between boards after $last frames:" >&2
  for board in "${boards[@]}"; do echo "  $board ${checksum[$board]}" >&2; done
  exit 1
fi
echo "Boxes after $last frames: checksum ${checksum[${boards[0]}]} on every board."
