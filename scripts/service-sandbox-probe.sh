#!/usr/bin/env bash
# Run by scripts/service-sandbox-run.sh inside its systemd, after rgbt-rig.service is ready:
# prints what the running service was given (one fact a line, read by the caller), stops it and
# prints how it ended.
set -uo pipefail
sleep 3  # the loop past its RT set-up
unit=rgbt-rig.service
state() { systemctl show "$unit" -p "$1" --value; }
echo "started: ActiveState=$(state ActiveState) SubState=$(state SubState)"
pid=$(state MainPID)
echo "user: $(ps -o user= -p "$pid") groups: $(id -nG "$(ps -o user= -p "$pid")")"
grep -E '^(NoNewPrivs|Seccomp|CapEff|VmLck):' "/proc/$pid/status"
for task in /proc/"$pid"/task/*; do  # chrt -p: the policy's line, then the priority's
  chrt -p "${task##*/}" | sed -n '/SCHED_FIFO/{n;s/.*priority: /fifo: /p}'
done
# The service's own view of the file system, through its mount namespace. Its /etc is the caller's
# copy, so a write that gets through lands there; root's, so only a read-only mount stops it.
if nsenter -t "$pid" -m touch /etc/rgbt-rig/written 2>/dev/null; then
  echo "etc: writable"
else
  echo "etc: read-only"
fi
[ -z "$(ls -A "/proc/$pid/root/home" 2>/dev/null)" ] && echo "home: empty"
systemctl stop "$unit"
echo "stopped: ActiveState=$(state ActiveState) Result=$(state Result)"
[ ! -s /var/lib/rgbt-rig/stats.json ] || echo "stats: $(stat -c %U /var/lib/rgbt-rig/stats.json)"
