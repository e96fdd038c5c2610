#!/usr/bin/env bash
# Cross-builds the board core (rt, calibration and their tests; RGBT_BUILD_RIG=OFF) for a board
# and runs the tests under qemu-user. Installs Debian's cross compiler, qemu-user-static and the
# board's -dev packages through multiarch when missing.
# Usage: scripts/cross-test.sh [aarch64|armhf]   (exit 77: Debian's archive unreachable)
set -euo pipefail
cd "$(dirname "$0")/.."
board=${1:-aarch64}
case "$board" in
  aarch64) arch=arm64 triplet=aarch64-linux-gnu ;;
  armhf) arch=armhf triplet=arm-linux-gnueabihf ;;
  *) echo "cross-test: unknown board $board (aarch64 or armhf)" >&2; exit 2 ;;
esac
packages=(g++-$triplet qemu-user-static libopencv-core-dev:$arch libopencv-imgproc-dev:$arch
          libgtest-dev:$arch)
source scripts/packages.sh
mapfile -t missing < <(missing_packages "${packages[@]}")
if [ ${#missing[@]} -gt 0 ]; then
  echo "cross-test: installing ${missing[*]}" >&2
  as_root dpkg --add-architecture "$arch"
  install_or_skip "cross-test $board" "${missing[@]}"
fi
build=build/cross-$board
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRGBT_BUILD_RIG=OFF \
  -DCMAKE_TOOLCHAIN_FILE="toolchains/$triplet.cmake" >/dev/null
cmake --build "$build"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"  # the core's tests are on virtual clocks
