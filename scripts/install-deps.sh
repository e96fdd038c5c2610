#!/usr/bin/env bash
# Installs the Debian 12 packages rgbt-rig builds against; does nothing when they are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build clang-format
  clang libclang-rt-dev  # scripts/fuzz.sh: libFuzzer and the sanitizers
  libeigen3-dev libopencv-dev libopencv-contrib-dev
  libgpiod-dev linux-libc-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libcpp-httplib-dev  # the console's HTTP server and `rgbt-rig ctl` (docs/console.md)
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-yaml  # tests/cli: session.yaml read back as YAML
  chromium chromium-driver python3-selenium  # tests/cli: the console in a real browser
  qemu-system-x86 busybox-static libelf1 xz-utils  # scripts/kernel-rig.sh: the kernel's drivers
)

source "$(dirname "$0")/packages.sh"
mapfile -t missing < <(missing_packages "${packages[@]}")
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
install_packages "${missing[@]}"
