#!/usr/bin/env bash
# Makes a board sysroot for cross-building the whole application (docs/boards.md).
# The board's -dev packages and their whole dependency closure come from Debian's archive through
# apt with a private, empty package state, and are unpacked with dpkg-deb: nothing is installed on
# the build machine, which keeps its own (amd64) OpenCV. Does nothing when the sysroot is complete.
# Usage: scripts/board-sysroot.sh [arm64|armhf] [DIR]   (default DIR: build/sysroot-ARCH;
#        exit 77: Debian's archive could not be reached)
set -euo pipefail
cd "$(dirname "$0")/.."
arch=${1:-arm64}
case "$arch" in
  arm64 | armhf) ;;
  *) echo "board-sysroot: unknown architecture $arch (arm64 or armhf)" >&2; exit 2 ;;
esac
root=${2:-build/sysroot-$arch}
# What the application builds against (scripts/install-deps.sh's libraries), plus the C and C++
# libraries the cross compiler links from the sysroot.
packages=(libc6-dev libstdc++-12-dev linux-libc-dev libeigen3-dev libopencv-dev
          libopencv-contrib-dev libgpiod-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
          libcpp-httplib-dev
          libgtest-dev libgmock-dev libbenchmark-dev)
stamp=$root/.board-sysroot
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$arch ${packages[*]}" ]; then
  echo "board-sysroot: $root is complete"
  exit 0
fi

# apt's package lists, downloads and (empty) dpkg status live beside the sysroot, so the build
# machine's apt state is neither read nor changed and the downloads survive a rebuilt sysroot.
state=$(realpath -m "$(dirname "$root")/apt-$arch")  # apt wants absolute paths
mkdir -p "$state/lists/partial" "$state/archives/partial"
: >"$state/status"
apt=(-o "Dir::State::status=$state/status" -o "Dir::State::Lists=$state/lists"
     -o "Dir::Cache=$state" -o Dir::Cache::archives=archives
     -o "APT::Architecture=$arch" -o "APT::Architectures=$arch"
     -o APT::Sandbox::User=root -o Debug::NoLocking=1)
source scripts/packages.sh
apt-get "${apt[@]}" update -qq --error-on=any >/dev/null ||
  skip_archive_unreachable "board-sysroot $arch"
# The closure as apt resolves it for an empty system, from lines like
# "Inst libc6 (2.36-9+deb12u10 Debian:12.10/stable [arm64]) []"; each entry: NAME VERSION ARCH.
mapfile -t closure < <(apt-get "${apt[@]}" install -s -qq --no-install-recommends \
  "${packages[@]}" | sed -n 's/^Inst \([^ ]*\) (\([^ ]*\) .*\[\([^]]*\)\]).*$/\1 \2 \3/p')
apt-get "${apt[@]}" install -qq --download-only --no-install-recommends -y "${packages[@]}" \
  >/dev/null

rm -rf "$root"
mkdir -p "$root/DEBIAN"
control=$(mktemp -d)
trap 'rm -rf "$control"' EXIT
for entry in "${closure[@]}"; do
  read -r name version debarch <<<"$entry"
  deb=$state/archives/${name}_${version//:/%3a}_$debarch.deb
  # Documentation and translations are a tenth of the unpacked size and no build needs them.
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$root" --exclude=./usr/share/doc \
    --exclude=./usr/share/man --exclude=./usr/share/locale
  rm -rf "${control:?}"/*
  dpkg-deb -e "$deb" "$control"
  # Libraries' symbols and shlibs files, gathered where dpkg-shlibdeps looks for those of a
  # package build tree (ROOT/DEBIAN), so that the board package's Depends can be computed
  # without a dpkg database for the sysroot.
  for file in symbols shlibs; do
    [ ! -f "$control/$file" ] || cat "$control/$file" >>"$root/DEBIAN/$file"
  done
  # Maintainer scripts do not run, so the links they would make with update-alternatives
  # (libblas.so.3 -> blas/libblas.so.3, which OpenCV needs) are made here.
  [ -f "$control/postinst" ] || continue
  sed -e ':join' -e '/\\$/N; s/\\\n//; tjoin' "$control/postinst" |
    { grep -oE 'update-alternatives --install([[:space:]]+[^[:space:]]+){3}' || true; } |
    while read -r _ _ link _ target; do
      if [ -e "$root$target" ] && [ ! -e "$root$link" ]; then
        ln -s "$(realpath -m --relative-to="$(dirname "$root$link")" "$root$target")" "$root$link"
      fi
    done
done
# Merged /usr as on an installed Debian 12 (lib -> usr/lib). Else the board's loader, looking in
# /lib/TRIPLET first, would find a library only in usr/lib and qemu-user, not finding
# SYSROOT/lib/TRIPLET/libfoo.so.1, would hand it the build machine's multiarch copy if any.
for dir in bin sbin lib; do
  if [ -d "$root/$dir" ]; then
    mkdir -p "$root/usr/$dir"
    cp -a "$root/$dir/." "$root/usr/$dir/"
    rm -rf "${root:?}/$dir"
  fi
  ln -s "usr/$dir" "$root/$dir"
done
# Nor should that loader read the build machine's /etc/ld.so.cache: an empty one is ignored.
mkdir -p "$root/etc"
: >"$root/etc/ld.so.cache"
# Absolute symlinks (libfoo.so -> /lib/TRIPLET/libfoo.so.1) would point into the build machine.
find "$root" -type l -lname '/*' -print0 | while IFS= read -r -d '' link; do
  target=$root$(readlink "$link")
  ln -sfn "$(realpath -m --relative-to="$(dirname "$link")" "$target")" "$link"
done
echo "$arch ${packages[*]}" >"$stamp"
echo "board-sysroot: $root: ${#closure[@]} packages, $(du -sh "$root" | cut -f1)"
