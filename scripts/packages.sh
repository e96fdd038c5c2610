# What the setup scripts share (sourced, not run): which Debian packages are missing, and
# installing them as root, through sudo when not root already.

# Prints each of the named packages that is not installed, one per line.
missing_packages() {
  local package
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      echo "$package"
  done
}

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# Returns 77 when apt could not fetch its package lists, that is when Debian's archive could not
# be reached, so that this skip stays distinct from a package that will not install.
install_packages() {
  as_root apt-get update -qq --error-on=any || return 77
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "$@" >/dev/null
}

# The last line and the exit of a script (named by $1) that skips because Debian's archive could
# not be reached: the one skip CI lets pass (scripts/ci-step.sh matches this line).
skip_archive_unreachable() {
  echo "SKIPPED: $1: Debian's archive unreachable"
  exit 77
}

# Installs the packages after $1, the script's name; skips the script when Debian's archive could
# not be reached, and fails it (exit 1) when apt could not install them otherwise.
install_or_skip() {
  local script=$1 status=0
  shift
  install_packages "$@" || status=$?
  [ "$status" -ne 77 ] || skip_archive_unreachable "$script"
  [ "$status" -eq 0 ] || { echo "$script: apt-get could not install $*" >&2; exit 1; }
}
