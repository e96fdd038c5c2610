#!/usr/bin/env bash
# Installs what is missing, builds the Release preset and runs the embedded default job (demo).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
build/release/app/rgbt-rig demo --out build/demo "$@"
