#!/usr/bin/env bash
# CI's rule for board steps: a skip passes only when Debian's archive was unreachable. Checks
# scripts/ci-step.sh on steps of known outcome, then the board scripts' own decision with apt
# faked: lists that cannot be fetched skip with the archive's line, a package that will not
# install fails.
# Usage: ci_step_test.sh CHECKOUT
set -uo pipefail
checkout=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
# expect STATUS COMMAND...: runs COMMAND with its output in $work/out.txt.
expect() {
  local want=$1 status=0
  shift
  "$@" >"$work/out.txt" 2>&1 || status=$?
  [ "$status" -eq "$want" ] || { cat "$work/out.txt" >&2; fail "$* exited $status, not $want"; }
}
step() { "$checkout/scripts/ci-step.sh" "$@"; }
unreachable="SKIPPED: cross-test aarch64: Debian's archive unreachable"

expect 0 step bash -c 'echo built; echo tested'
expect 3 step bash -c 'echo broken; exit 3'
expect 0 step bash -c "echo installing; echo \"$unreachable\"; exit 77"
grep -q "skipped, as Debian's archive was unreachable" "$work/out.txt" || fail "the skip went unsaid"
expect 1 step bash -c 'echo "SKIPPED: qemu-user-static could not be installed"; exit 77'
expect 1 step bash -c "echo \"$unreachable\"; echo 'then something else'; exit 77"
expect 1 step bash -c 'exit 77'

# Fakes for the board scripts: no package installed, root through a sudo that runs the command,
# and an apt-get whose update fails (no archive) or whose install fails (a broken package).
mkdir -p "$work/bin"
printf '#!/bin/sh\nexit 1\n' >"$work/bin/dpkg-query"
printf '#!/bin/sh\nexit 0\n' >"$work/bin/dpkg"
printf '#!/bin/sh\nexec "$@"\n' >"$work/bin/sudo"
cat >"$work/bin/apt-get" <<'APT'
#!/bin/sh
for argument; do
  case "$argument" in
    update) [ "$FAKE_APT" != unreachable ]; exit ;;
    install) exit 100 ;;
  esac
done
APT
chmod +x "$work/bin"/*
export PATH="$work/bin:$PATH"
for script in "cross-test.sh armhf" "board-package-test.sh arm64"; do
  read -r name board <<<"$script"
  FAKE_APT=unreachable expect 77 "$checkout/scripts/$name" "$board"
  last=$(tail -n 1 "$work/out.txt")
  [[ $last == "SKIPPED: "*": Debian's archive unreachable" ]] || fail "$script's last line: $last"
  FAKE_APT=unreachable expect 0 step "$checkout/scripts/$name" "$board"
  FAKE_APT=broken expect 1 "$checkout/scripts/$name" "$board"
  grep -q "apt-get could not install" "$work/out.txt" || fail "$script did not say what failed"
done
echo "ci-step: only the archive's skip passes"
