#!/usr/bin/env bash
# Builds rgbt-rig in Release for a Debian install (/usr, /etc) and packages it:
# build/package/rgbt-rig_VERSION_ARCH.deb (or under $RGBT_PACKAGE_BUILD). Given a board
# architecture, cross-builds against that board's sysroot (scripts/board-sysroot.sh, made when
# missing) in build/package-ARCH, and the package is the board's: its Architecture, and Depends
# from the sysroot's libraries.
# Usage: scripts/package.sh [arm64|armhf] [extra cmake arguments]
#        (exit 77: a board's compiler or sysroot could not be had: Debian's archive unreachable)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
case "${1:-}" in
  arm64) board=arm64 triplet=aarch64-linux-gnu ;;
  armhf) board=armhf triplet=arm-linux-gnueabihf ;;
  *) board= ;;
esac
if [ -n "$board" ]; then
  shift
  source scripts/packages.sh
  mapfile -t missing < <(missing_packages "g++-$triplet")
  [ ${#missing[@]} -eq 0 ] || install_or_skip "package $board" "${missing[@]}"
  scripts/board-sysroot.sh "$board"
  build=${RGBT_PACKAGE_BUILD:-build/package-$board}
  set -- -DCMAKE_TOOLCHAIN_FILE="toolchains/$triplet.cmake" \
    -DRGBT_SYSROOT="$PWD/build/sysroot-$board" "$@"
else
  build=${RGBT_PACKAGE_BUILD:-build/package}
fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRGBT_BUILD_TESTS=OFF \
  -DCMAKE_INSTALL_PREFIX=/usr -DCMAKE_INSTALL_SYSCONFDIR=/etc "$@" >/dev/null
cmake --build "$build" --target rgbt-rig
(cd "$build" && cpack -G DEB)
ls "$build"/*.deb
