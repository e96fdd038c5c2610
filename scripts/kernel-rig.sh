#!/usr/bin/env bash
# Runs a command in a Debian 12 kernel under qemu (TCG), with vivid cameras and a gpio-sim chip.
#
# Usage: scripts/kernel-rig.sh [-w DIR]... COMMAND [ARG]...
#
# The guest sees the host's root read-only (9p) with a tmpfs /tmp, each -w DIR writable at its
# own path, /dev/video0 (CCD: vivid) and /dev/video1 (thermal: vivid), and gpiochip0 from
# gpio-sim with lines named as config/rig.yaml wires them. The command runs as root in the same
# working directory; it finds the chip's name in $KERNEL_RIG_CHIP and its lines' sysfs folder
# (sim_gpioN/pull drives an input, sim_gpioN/value reads an output) in $KERNEL_RIG_SIM. The script
# exits with the command's status, or 77 (SKIPPED) when qemu or the kernel cannot be had.
#
# The kernel, its modules and the headers come from the Debian archive (apt-get download) into
# build/kernel-rig; nothing is installed on the host. Debian's kernel leaves out gpio-sim
# (CONFIG_GPIO_SIM is not set, nor IRQ_SIM), so it is built here from Debian's own source package
# as an out-of-tree module against the matching headers.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
cache=${KERNEL_RIG_CACHE:-$repo/build/kernel-rig}
timeout_s=${KERNEL_RIG_TIMEOUT:-600}
writable=()
while getopts w: option; do
  case $option in
    w) writable+=("$(cd "$OPTARG" && pwd)") ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: $0 [-w DIR]... COMMAND [ARG]..." >&2; exit 2; }
# The guest's /tmp is its own, which would hide a checkout or a working directory under the
# host's /tmp (a CI clone, say): those are shared at their own paths too.
[[ $repo != /tmp/* ]] || writable+=("$repo")
[[ $PWD != /tmp/* || $PWD == "$repo"/* ]] || writable+=("$PWD")

skip() { echo "SKIPPED: $*"; exit 77; }
for tool in qemu-system-x86_64 busybox apt-get dpkg-deb make gcc-12 gzip; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (scripts/install-deps.sh)"
done
busybox --list | grep -x cpio >/dev/null || skip "this busybox has no cpio"

# The kernel, vivid and its dependencies, 9p over virtio, and gpio-sim, in one initramfs.
fetch_kernel() {
  local image release headers work kdir line module
  image=$(apt-cache depends linux-image-amd64 2>/dev/null |
    awk '/Depends: linux-image-/ {print $2; exit}')
  [ -n "$image" ] || skip "no Debian archive to fetch from (apt-cache depends linux-image-amd64)"
  release=${image#linux-image-}
  headers=linux-headers-$release
  work=$cache/fetch
  rm -rf "$work" && mkdir -p "$work"
  echo "kernel-rig: fetching $image and its headers into $cache" >&2
  (cd "$work" && apt-get download -q "$image" "$headers" "${headers%-amd64}-common" \
    "linux-kbuild-${release%%.0-*}" "linux-source-${release%%.0-*}" 2>&1 |
    { grep -v '^W:' >&2 || true; }) || skip "apt-get download $image failed"
  for deb in "$work"/linux-{image,headers,kbuild}-*.deb; do dpkg-deb -x "$deb" "$work/root"; done
  kdir=$work/root/usr/src/$headers
  sed -i "s|/usr/src/|$work/root/usr/src/|" "$kdir/Makefile"  # the headers include by absolute path

  # gpio-sim.c with irq_sim.c linked in; irq_to_desc() is not exported to modules, and
  # generic_handle_irq() runs the same handle_simple_irq() the domain installed.
  local sim=$work/gpio-sim source
  mkdir -p "$sim"
  dpkg-deb --fsys-tarfile "$work"/linux-source-*.deb |
    tar -xO --wildcards './usr/src/linux-source-*.tar.xz' | xz -dc |
    tar -x -C "$work" --wildcards '*/gpio/gpio-sim.c' '*/gpio/gpiolib.h' '*/irq/irq_sim.c'
  source=$work/linux-source-${release%%.0-*}  # the tarball's top folder
  cp "$source/drivers/gpio/gpiolib.h" "$source/kernel/irq/irq_sim.c" "$sim/"
  cp "$source/drivers/gpio/gpio-sim.c" "$sim/gpio-sim-main.c"
  sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$sim/irq_sim.c"
  printf 'obj-m := gpio-sim.o\ngpio-sim-y := gpio-sim-main.o irq_sim.o\n' >"$sim/Kbuild"
  make -s -C "$kdir" M="$sim" modules >&2
  local modules=$work/root/lib/modules/$release
  mkdir -p "$modules/extra" && cp "$sim/gpio-sim.ko" "$modules/extra/"
  busybox depmod -b "$work/root" "$release"

  for module in virtio_pci 9pnet_virtio 9p vivid extra/gpio-sim; do
    line=$(grep -E "^(kernel/.*/)?$module\.ko:" "$modules/modules.dep")
    for file in ${line/:/}; do
      mkdir -p "$cache/modules/$(dirname "$file")" && cp "$modules/$file" "$cache/modules/$file"
    done
  done
  cp "$modules"/modules.{dep,alias,symbols,builtin,order} "$cache/modules/"
  cp "$work/root/boot/vmlinuz-$release" "$cache/vmlinuz"
  echo "$release" >"$cache/release"
  rm -rf "$work"  # 500 MB unpacked: only the kernel and the modules the guest loads are kept
}

build_initrd() {
  local initrd=$cache/initrd release
  release=$(cat "$cache/release")
  rm -rf "$initrd" && mkdir -p "$initrd"/{bin,dev,proc,sys,host,state,lib/modules}
  cp "$(command -v busybox)" "$initrd/bin/busybox"
  install -m 755 "$repo/scripts/kernel-rig-init.sh" "$initrd/init"
  cp -r "$cache/modules" "$initrd/lib/modules/$release"
  (cd "$initrd" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1) >"$cache/initrd.gz"
  rm -rf "$initrd"
}

mkdir -p "$cache"
exec 9>"$cache/lock" && flock 9  # build trees that test at once share one cache
[ -f "$cache/release" ] || fetch_kernel
[ "$cache/initrd.gz" -nt "$repo/scripts/kernel-rig-init.sh" ] || build_initrd
flock -u 9

# The guest reads what to run from the state folder and writes its output and status back.
state=$(mktemp -d)
trap 'rm -rf "$state"' EXIT
{
  printf 'cd %q\n' "$PWD"
  printf '%q ' "$@"
  echo
} >"$state/command"
printf '%s\n' "${writable[@]}" >"$state/writable"
shares=(-virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap"
  -virtfs "local,path=$state,mount_tag=state,security_model=none,multidevs=remap")
for i in "${!writable[@]}"; do
  shares+=(-virtfs "local,path=${writable[$i]},mount_tag=rw$i,security_model=none,multidevs=remap")
done

started=$(date +%s)
timeout "$timeout_s" qemu-system-x86_64 -machine q35 -cpu max -accel tcg,thread=multi \
  -smp 2 -m 1G -nographic -no-reboot -kernel "$cache/vmlinuz" -initrd "$cache/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1 loglevel=4" "${shares[@]}" \
  >"$state/console.log" 2>&1 </dev/null || true
cat "$state/stdout" 2>/dev/null || true
cat "$state/stderr" >&2 2>/dev/null || true
if [ ! -f "$state/status" ]; then
  echo "kernel-rig: no status from the guest after $(($(date +%s) - started)) s; its console:" >&2
  tail -n 40 "$state/console.log" >&2
  exit 1
fi
echo "kernel-rig: guest $(cat "$state/release" 2>/dev/null), booted in $(cat "$state/boot_s") s," \
  "command exited $(cat "$state/status") after $(($(date +%s) - started)) s in all" >&2
exit "$(cat "$state/status")"
