#!/usr/bin/env bash
# Runs one of CI's board steps, which may skip (exit 77) only because Debian's archive was
# unreachable, as the step then says in its last line (skip_archive_unreachable in
# scripts/packages.sh). That skip passes, and says so; any other skip fails CI, so CI cannot go
# green with a board's tests not run.
# Usage: scripts/ci-step.sh COMMAND [ARG]...
set -uo pipefail
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$@" | tee "$log"
status=${PIPESTATUS[0]}
[ "$status" -ne 0 ] || exit 0
last=$(tail -n 1 "$log")
if [ "$status" -eq 77 ] && [[ $last == "SKIPPED: "*": Debian's archive unreachable" ]]; then
  echo "ci-step: $*: skipped, as Debian's archive was unreachable"
  exit 0
fi
[ "$status" -ne 77 ] || { echo "ci-step: $*: skipped, which CI refuses: $last" >&2; exit 1; }
echo "ci-step: $*: exited $status" >&2
exit "$status"
