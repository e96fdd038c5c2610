#!/usr/bin/env bash
# Cross-builds the whole application and its .deb for a board (scripts/package.sh ARCH, against
# scripts/board-sysroot.sh's sysroot), checks the package is the board's, and runs the packaged
# binary under qemu-user on the sysroot: the simulated rig for 2 s and a check of config/rig.yaml.
# Usage: scripts/board-package-test.sh [arm64|armhf]   (exit 77: Debian's archive unreachable)
set -euo pipefail
cd "$(dirname "$0")/.."
arch=${1:-arm64}
case "$arch" in
  arm64) qemu="qemu-aarch64-static" ;;
  armhf) qemu="qemu-arm-static" ;;
  *) echo "board-package-test: unknown architecture $arch (arm64 or armhf)" >&2; exit 2 ;;
esac
source scripts/packages.sh
mapfile -t missing < <(missing_packages qemu-user-static)
[ ${#missing[@]} -eq 0 ] || install_or_skip "board-package-test $arch" "${missing[@]}"
status=0
scripts/package.sh "$arch" || status=$?
[ "$status" -ne 77 ] || skip_archive_unreachable "board-package-test $arch"
[ "$status" -eq 0 ]

build=${RGBT_PACKAGE_BUILD:-build/package-$arch}
deb=$(ls "$build"/rgbt-rig_*_"$arch".deb)
packaged=$(dpkg-deb -f "$deb" Architecture)
[ "$packaged" = "$arch" ] || { echo "board-package-test: $deb is for $packaged" >&2; exit 1; }
dpkg-deb -f "$deb" Depends | grep -q libopencv-core406 ||
  { echo "board-package-test: $deb's Depends lack the board's libraries" >&2; exit 1; }
# The packaged binary, not the build tree's: what the board would run.
unpacked=$(mktemp -d)
trap 'rm -rf "$unpacked"' EXIT
dpkg-deb -x "$deb" "$unpacked"
run=("$qemu" -L "build/sysroot-$arch" "$unpacked/usr/bin/rgbt-rig")
"${run[@]}" run --virtual-clock --seconds 2 | tee "$unpacked/run.txt"
grep -q "^tracking success" "$unpacked/run.txt"  # the run reached its report
"${run[@]}" config --check config/rig.yaml
echo "board-package-test: $deb: $(dpkg-deb -f "$deb" Depends)"
