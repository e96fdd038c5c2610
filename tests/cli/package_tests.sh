#!/usr/bin/env bash
# End-to-end checks of the .deb of scripts/package.sh and `cmake --install`; exit 77 means skipped.
# Usage: package_tests.sh CASE RGBT_RIG SHARED_DATA; CASE: package-deb
source "$(dirname "$0")/cli_support.sh" || exit 1

case "$case_name" in
  package-deb)
    # The .deb from a build of its own (Release, /usr and /etc), its contents and control files;
    # then a prefix install from the build under test.
    RGBT_PACKAGE_BUILD="$work/build" "$checkout/scripts/package.sh" >"$work/out.txt" 2>&1 ||
      { tail -20 "$work/out.txt" >&2; fail "package.sh exited"; }
    deb=$(ls "$work"/build/rgbt-rig_*_"$(dpkg --print-architecture)".deb) || fail "no .deb"
    dpkg-deb -c "$deb" >"$work/contents.txt"
    for file in ./usr/bin/rgbt-rig ./etc/rgbt-rig/rig.yaml ./etc/rgbt-rig/sim.yaml \
      ./usr/lib/systemd/system/rgbt-rig.service ./usr/lib/udev/rules.d/60-rgbt-rig.rules \
      ./usr/share/doc/rgbt-rig/calibration.md ./usr/share/rgbt-rig/cameras/lepton35-purethermal.yaml; do
      expect_in "$file" "$work/contents.txt"
    done
    for profile in "$checkout"/config/cameras/*.yaml; do
      expect_in "./usr/share/rgbt-rig/cameras/$(basename "$profile")" "$work/contents.txt"
    done
    dpkg-deb -I "$deb" >"$work/info.txt"
    expect_in "Package: rgbt-rig" "$work/info.txt"
    expect_in "adduser" "$work/info.txt"
    expect_in "libgpiod2" "$work/info.txt"
    expect_in "libopencv-core406" "$work/info.txt"
    dpkg-deb -e "$deb" "$work/control"
    expect_in "/etc/rgbt-rig/rig.yaml" "$work/control/conffiles"
    [ -x "$work/control/postinst" ] || fail "postinst is not executable"
    expect_in 'GROUP="rgbt"' "$checkout/config/60-rgbt-rig.rules"
    dpkg-deb -x "$deb" "$work/unpacked"
    "$work/unpacked/usr/bin/rgbt-rig" config --check "$work/unpacked/etc/rgbt-rig/rig.yaml" \
      >"$work/out.txt" || fail "the packaged binary refused the packaged rig.yaml"
    "$work/unpacked/usr/bin/rgbt-rig" config --check \
      "$work/unpacked/usr/share/rgbt-rig/cameras/boson640.yaml" >"$work/out.txt" ||
      fail "the packaged binary refused the packaged Boson 640 profile"
    cmake --install "$(dirname "$rig")/.." --prefix "$work/prefix" >/dev/null || fail "cmake --install"
    for file in bin/rgbt-rig etc/rgbt-rig/rig.yaml lib/systemd/system/rgbt-rig.service \
      lib/udev/rules.d/60-rgbt-rig.rules; do
      [ -e "$work/prefix/$file" ] || fail "cmake --install left out $file"
    done
    "$work/prefix/bin/rgbt-rig" --version >/dev/null || fail "the installed binary does not run"
    if [ -d /run/systemd/system ] && [ "$(id -u)" -eq 0 ]; then
      # The unit as packaged, but on the simulated rig: this machine has no rig hardware.
      dpkg -i "$deb" >/dev/null || fail "dpkg -i"
      dropin=/run/systemd/system/rgbt-rig.service.d
      mkdir -p "$dropin"
      printf '[Service]\nExecStart=\nExecStart=/usr/bin/rgbt-rig run --seconds 0\n' >"$dropin/sim.conf"
      systemctl daemon-reload
      systemctl start rgbt-rig.service || fail "systemctl start"
      sleep 3
      systemctl is-active --quiet rgbt-rig.service || fail "the service is not active"
      systemctl stop rgbt-rig.service || fail "systemctl stop"
      rm -r "$dropin"
      dpkg -r rgbt-rig >/dev/null || fail "dpkg -r"
    else
      echo "systemd is not running here: the service was not started and stopped"
    fi
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
