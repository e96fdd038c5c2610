#!/usr/bin/env bash
# The shipped unit's sandbox: systemd-analyze rates it 3.0 or lower, every exposure it still has
# is explained by an "Exposed (KEY" comment in the unit, and systemd reads every line of it.
# Usage: service_sandbox_test.sh UNIT RGBT_RIG   (exit 77: no systemd-analyze here)
set -uo pipefail
unit=$1
rig=$2
limit=30  # systemd-analyze's --threshold counts tenths: 3.0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
command -v systemd-analyze >/dev/null ||
  { echo "SKIPPED: systemd-analyze is not installed (package systemd)"; exit 77; }

systemd-analyze security --offline=yes --no-pager --threshold="$limit" "$unit" >"$work/security.txt"
status=$?
rating=$(sed -n 's/^→ Overall exposure level for [^:]*: \([0-9.]*\) .*/\1/p' "$work/security.txt")
[ -n "$rating" ] || { cat "$work/security.txt" >&2; fail "no overall exposure level for $unit"; }
[ "$status" -eq 0 ] || { grep '^✗' "$work/security.txt" >&2; fail "$unit rates $rating, above 3.0"; }

# Each exposure's setting (the name before its first '=') named by a comment in the unit.
unexplained=$(grep '^✗' "$work/security.txt" | awk '{print $2}' | cut -d= -f1 | sort -u |
  while read -r key; do grep -qF "# Exposed ($key" "$unit" || echo "$key"; done)
[ -z "$unexplained" ] || fail "$unit does not explain its exposure through:" $unexplained

# verify reads the unit as systemd would and warns of an unknown key or syscall group, with a
# zero exit; the binary it checks for is the one under test.
sed "s|/usr/bin/rgbt-rig|$rig|" "$unit" >"$work/rgbt-rig.service"
systemd-analyze verify "$work/rgbt-rig.service" >"$work/verify.txt" 2>&1 ||
  { cat "$work/verify.txt" >&2; fail "systemd-analyze verify refused $unit"; }
[ ! -s "$work/verify.txt" ] || { cat "$work/verify.txt" >&2; fail "systemd-analyze verify warned"; }
echo "$unit: exposure $rating (at most 3.0)"
