#!/usr/bin/env bash
# Starts config/rgbt-rig.service under a real systemd, for a machine where systemd is not PID 1,
# and checks that its sandbox leaves the rig what it needs: systemd is PID 1 of its own PID, mount
# and cgroup namespaces, on an overlay of / (nothing on the machine changes) holding the binary,
# the unit and config/rig.yaml with its cameras and GPIO lines switched to the in-memory fakes,
# and the user that packaging/debian/postinst makes. The unit runs as shipped, with a drop-in
# that only adds --force (no calibration here), --stats into its state folder and output to files.
# Usage: scripts/service-sandbox-run.sh RGBT_RIG   (root; exit 77: no namespaces or no systemd)
set -euo pipefail
checkout=$(cd "$(dirname "$0")/.." && pwd)
rig=$(realpath "$1")
skip() { echo "SKIPPED: service-sandbox-run: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root (namespaces, an overlay mount)"
[ -x /lib/systemd/systemd ] || skip "systemd is not installed"
unshare --mount --pid --fork true 2>/dev/null || skip "no mount and PID namespaces here"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/out"

# The limits the unit grants need CAP_SYS_RESOURCE in the service manager to be raised past this
# shell's hard limits. Where they cannot be (a container), the drop-in grants the capabilities
# the limits stand for instead, so the system call filter is still what SCHED_FIFO and mlockall
# have to pass.
dropin=$'[Service]\nExecStart=\nExecStart=/usr/bin/rgbt-rig run --config /etc/rgbt-rig/rig.yaml --seconds 0 --force --stats /var/lib/rgbt-rig/stats.json\nStandardOutput=file:/out/rig.txt\nStandardError=file:/out/rig-err.txt\n'
if [ "$(ulimit -Hr)" -lt 90 ] || [ "$(ulimit -Hl)" != unlimited ]; then
  echo "service-sandbox-run: hard limits here: rtprio $(ulimit -Hr), memlock $(ulimit -Hl);" \
    "CAP_SYS_NICE and CAP_IPC_LOCK stand in for LimitRTPRIO and LimitMEMLOCK"
  dropin+=$'AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK\nCapabilityBoundingSet=CAP_SYS_NICE CAP_IPC_LOCK\n'
fi

# Inside the namespaces: the overlay, the API file systems, the install, then systemd itself.
cat >"$work/boot.sh" <<'BOOT'
set -euo pipefail
work=$1 rig=$2 checkout=$3 dropin=$4
root=$work/layers/root
mkdir -p "$work/layers"
mount -t tmpfs layers "$work/layers"  # the overlay's upper layer may not lie inside its lower
mkdir -p "$work/layers/upper" "$work/layers/work" "$root"
mount -t overlay overlay -o "lowerdir=/,upperdir=$work/layers/upper,workdir=$work/layers/work" "$root"
mount --rbind /dev "$root/dev"
mount -t proc proc "$root/proc"
mount --rbind /sys "$root/sys"
mount -t cgroup2 cgroup2 "$root/sys/fs/cgroup"
mount -t tmpfs run "$root/run"
mount -t tmpfs tmp "$root/tmp"
mkdir -p "$root/out" && mount --bind "$work/out" "$root/out"
install -m 755 "$rig" "$root/usr/bin/rgbt-rig"
mkdir -p "$root/etc/rgbt-rig"
sed -e 's|device: /dev/video[0-9]*|device: fake|' -e 's|backend: libgpiod|backend: fake|' \
  "$checkout/config/rig.yaml" >"$root/etc/rgbt-rig/rig.yaml"
install -m 755 "$checkout/packaging/debian/postinst" "$root/tmp/postinst"
chroot "$root" /tmp/postinst configure >/dev/null 2>&1
units=$root/etc/rgbt-check
mkdir -p "$units/rgbt-rig.service.d"
cp "$checkout/config/rgbt-rig.service" "$units/"
printf '%s' "$dropin" >"$units/rgbt-rig.service.d/check.conf"
for target in sysinit basic shutdown; do printf '[Unit]\nDescription=%s\n' "$target" >"$units/$target.target"; done
cp "$checkout/scripts/service-sandbox-probe.sh" "$root/tmp/probe.sh"
printf '[Unit]\nWants=rgbt-rig.service\nAfter=rgbt-rig.service\n[Service]\nType=oneshot\nStandardOutput=file:/out/probe.txt\nStandardError=inherit\nExecStart=/bin/bash /tmp/probe.sh\nExecStopPost=/bin/systemctl --force exit\n' >"$units/rgbt-check.service"
exec env -i container=rgbt-check SYSTEMD_UNIT_PATH=/etc/rgbt-check /usr/sbin/chroot "$root" \
  /lib/systemd/systemd --system --unit=rgbt-check.service
BOOT
timeout 120 unshare --mount --pid --fork --kill-child --cgroup --propagation private \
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
expect '^root: ro$'                  # ProtectSystem=strict
expect '^home: empty$'               # ProtectHome
expect '^stopped: ActiveState=inactive Result=success$'  # SIGTERM: the summary, exit 0
expect '^stats: rgbt$'               # the state folder is its own and writable
if grep -E 'refused|denied|not permitted' "$work/out/rig-err.txt"; then
  fail "the rig was refused something"
fi
grep -q '^cycles [1-9]' "$work/out/rig.txt" || fail "the run printed no summary"
echo "service-sandbox-run: the unit started, ran at SCHED_FIFO with locked memory, stopped cleanly"
