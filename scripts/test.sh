#!/usr/bin/env bash
# Installs what is missing, builds the developer preset with warnings as errors and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset dev -DRGBT_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build --preset dev
# As many tests at once as the machine has cores; those on the real clock run alone (tests/CMakeLists.txt).
ctest --preset dev --output-on-failure -j "$(nproc)" "$@"
