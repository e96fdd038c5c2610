#!/usr/bin/env bash
# Starts config/rgbt-rig.service under a real systemd, for a machine where systemd is not PID 1,
# and checks that its sandbox leaves the rig what it needs. systemd is PID 1 of its own PID,
# mount and cgroup namespaces, in which /etc is a copy (for the user that
# packaging/debian/postinst makes, and config/rig.yaml with its cameras and GPIO lines switched
# to the in-memory fakes) and /run and /var/lib are empty: nothing on the machine changes. The
# unit runs as shipped, with a drop-in that only adds --force (no calibration here), --stats
# into its state folder and its output to files, and runs the binary given from /run.
# Inside scripts/kernel-rig.sh's guest ($KERNEL_RIG_CHIP set) the rig drives the kernel's vivid
# cameras and gpio-sim chip instead, their nodes' groups set as config/60-rgbt-rig.rules sets
# them, so that DeviceAllow is what the cameras and the chip have to pass.
# Usage: scripts/service-sandbox-run.sh RGBT_RIG   (root; exit 77: no namespaces or no systemd)
#        scripts/kernel-rig.sh scripts/service-sandbox-run.sh RGBT_RIG
set -euo pipefail
checkout=$(cd "$(dirname "$0")/.." && pwd)
rig=$(realpath "$1")
skip() { echo "SKIPPED: service-sandbox-run: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (namespaces)"
[ -x /lib/systemd/systemd ] || skip "systemd is not installed"
unshare --mount --pid --fork --cgroup true 2>/dev/null || skip "no mount, PID and cgroup namespaces"
# rig.yaml locks memory, which for AddressSanitizer's shadow would be terabytes.
! ldd "$rig" | grep -q libasan || skip "$rig is built with AddressSanitizer"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/out"

# The limits the unit grants need CAP_SYS_RESOURCE in the service manager to be raised past this
# shell's hard limits. Where they cannot be (a container), the drop-in grants the capabilities
# the limits stand for instead, so the system call filter is still what SCHED_FIFO and mlockall
# have to pass.
dropin=$'[Service]\nExecStart=\nExecStart=/run/rgbt-check/rgbt-rig run --config /etc/rgbt-rig/rig.yaml --seconds 0 --force --stats /var/lib/rgbt-rig/stats.json\nStandardOutput=file:/run/rgbt-check/out/rig.txt\nStandardError=file:/run/rgbt-check/out/rig-err.txt\n'
if ! (ulimit -Hr 90 && ulimit -Hl unlimited) 2>/dev/null; then
  echo "service-sandbox-run: hard limits here: rtprio $(ulimit -Hr), memlock $(ulimit -Hl);" \
    "CAP_SYS_NICE and CAP_IPC_LOCK stand in for LimitRTPRIO and LimitMEMLOCK"
  dropin+=$'AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK\nCapabilityBoundingSet=CAP_SYS_NICE CAP_IPC_LOCK\n'
fi

# Emulation (TCG) is some 20x slower than the rig: there the watchdog and the stop wait longer.
[ -z "${KERNEL_RIG_CHIP:-}" ] || dropin+=$'WatchdogSec=30\nTimeoutStopSec=60\n'

# Inside the namespaces: the private file systems, the install, then systemd itself.
cat >"$work/boot.sh" <<'BOOT'
set -euo pipefail
work=$1 rig=$2 checkout=$3 dropin=$4
mount -t proc proc /proc
mount -t cgroup2 cgroup2 /sys/fs/cgroup
mkdir "$work/etc" && cp -a /etc/. "$work/etc/" && mount --bind "$work/etc" /etc
mount -t tmpfs var-lib /var/lib
mount -t tmpfs run /run
check=/run/rgbt-check
mkdir -p "$check/out" "$check/units/rgbt-rig.service.d"
mount --bind "$work/out" "$check/out"
install -m 755 "$rig" "$check/rgbt-rig"
"$checkout/packaging/debian/postinst" configure >/dev/null 2>&1
mkdir -p /etc/rgbt-rig
if [ -n "${KERNEL_RIG_CHIP:-}" ]; then
  # The kernel test's frames (vivid at 320x180) on the chip gpio-sim made.
  sed -e 's/width: 640/width: 320/; s/height: 480/height: 180/' \
    -e 's/^start_box: .*/start_box: {x: 141, y: 61, w: 40, h: 60}/' \
    -e "s/chip: gpiochip0/chip: $KERNEL_RIG_CHIP/" "$checkout/config/rig.yaml" >/etc/rgbt-rig/rig.yaml
  chgrp video /dev/video[0-9]* && chgrp rgbt /dev/gpiochip[0-9]*
  chmod 660 /dev/video[0-9]* /dev/gpiochip[0-9]*
  # The home switch closes 0.5 s after ENABLE (active-low) asserts, so that homing ends.
  lines=$KERNEL_RIG_SIM
  (until [ "$(cat "$lines/sim_gpio22/value")" = 0 ]; do sleep 0.05; done
   sleep 0.5 && echo pull-down >"$lines/sim_gpio13/pull" && sleep 0.3 &&
   echo pull-up >"$lines/sim_gpio13/pull") &
else
  sed -e 's|device: /dev/video[0-9]*|device: fake|' -e 's|backend: libgpiod|backend: fake|' \
    "$checkout/config/rig.yaml" >/etc/rgbt-rig/rig.yaml
fi
units=$check/units
cp "$checkout/config/rgbt-rig.service" "$units/"
printf '%s' "$dropin" >"$units/rgbt-rig.service.d/check.conf"
for target in sysinit basic shutdown; do printf '[Unit]\nDescription=%s\n' "$target" >"$units/$target.target"; done
cp "$checkout/scripts/service-sandbox-probe.sh" "$check/probe.sh"
printf '[Unit]\nWants=rgbt-rig.service\nAfter=rgbt-rig.service\n[Service]\nType=oneshot\nStandardOutput=file:%s/out/probe.txt\nStandardError=inherit\nExecStart=/bin/bash %s/probe.sh\nExecStopPost=/bin/systemctl --force exit\n' \
  "$check" "$check" >"$units/rgbt-check.service"
exec env -i container=rgbt-check SYSTEMD_UNIT_PATH="$units" /lib/systemd/systemd --system \
  --unit=rgbt-check.service
BOOT
timeout 300 unshare --mount --pid --fork --kill-child --cgroup --propagation private \
  bash "$work/boot.sh" "$work" "$rig" "$checkout" "$dropin" >"$work/systemd.txt" 2>&1 || true

fail() {
  for file in "$work"/systemd.txt "$work"/out/*; do echo "--- $file" && tail -20 "$file"; done >&2
  echo "FAIL: service-sandbox-run: $*" >&2
  exit 1
}
expect() { grep -qE -- "$1" "$work/out/probe.txt" || fail "expected /$1/ of the running service"; }
[ -s "$work/out/probe.txt" ] || fail "the probe did not run"
expect '^started: ActiveState=active SubState=running$'  # Type=notify: READY=1 came through
expect '^user: rgbt groups: .*\bvideo\b'
expect '^NoNewPrivs:\s+1$'
expect '^Seccomp:\s+2$'
expect '^fifo: [1-9]'                # a thread at SCHED_FIFO: sched_setscheduler passed the filter
expect '^VmLck:\s+[1-9][0-9]* kB$'   # mlockall passed
expect '^etc: read-only$'            # ProtectSystem=strict
expect '^home: empty$'               # ProtectHome
expect '^stopped: ActiveState=inactive Result=success$'  # SIGTERM: the summary, exit 0
expect '^stats: rgbt$'               # the state folder is its own and writable
if grep -E 'refused|denied|not permitted' "$work/out/rig-err.txt"; then
  fail "the rig was refused something"
fi
grep -q '^cycles [1-9]' "$work/out/rig.txt" || fail "the run printed no summary"
echo "service-sandbox-run: the unit started, ran at SCHED_FIFO with locked memory, stopped cleanly"
