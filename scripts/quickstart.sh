#!/usr/bin/env bash
# Installs what is missing, builds the Release preset, runs the simulated rig for 10 s, then the
# embedded evaluation job (demo).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
build/release/app/rgbt-rig run --seconds 10
build/release/app/rgbt-rig demo --out build/demo "$@"
