#!/usr/bin/env bash
# Builds rgbt-rig in Release for a Debian install (/usr, /etc) and packages it:
# build/package/rgbt-rig_VERSION_ARCH.deb (or under $RGBT_PACKAGE_BUILD).
# Usage: scripts/package.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build=${RGBT_PACKAGE_BUILD:-build/package}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRGBT_BUILD_TESTS=OFF \
  -DCMAKE_INSTALL_PREFIX=/usr -DCMAKE_INSTALL_SYSCONFDIR=/etc "$@" >/dev/null
cmake --build "$build" --target rgbt-rig
(cd "$build" && cpack -G DEB)
ls "$build"/*.deb
