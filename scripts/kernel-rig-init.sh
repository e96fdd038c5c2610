#!/bin/busybox sh
# /init of scripts/kernel-rig.sh's guest: mounts the host, loads vivid and gpio-sim, runs the command.
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
modprobe virtio_pci && modprobe 9pnet_virtio && modprobe 9p
p9='-t 9p -o trans=virtio,version=9p2000.L,msize=262144'
mount $p9,cache=loose,ro hostroot /host
mount $p9 state /state
done_with() { echo "$1" >/state/status; sync; poweroff -f; }
trap 'done_with 1' EXIT
cut -d' ' -f1 /proc/uptime >/state/boot_s
uname -r >/state/release
mount -t tmpfs tmp /host/tmp
i=0
while read -r dir; do
  [ -n "$dir" ] || continue
  mkdir -p "/host$dir" && mount $p9 "rw$i" "/host$dir"
  i=$((i + 1))
done </state/writable

# Two single-planar capture-only vivid instances, each with one webcam input: /dev/video0 and 1.
modprobe vivid n_devs=2 node_types=0x1,0x1 multiplanar=1,1 num_inputs=1,1 input_types=0,0
# A 32-line chip named the way config/rig.yaml wires the turntable.
modprobe gpio-sim
mount -t configfs none /sys/kernel/config
sim=/sys/kernel/config/gpio-sim/rig
mkdir $sim $sim/bank0
echo 32 >$sim/bank0/num_lines
echo rgbt-rig-sim >$sim/bank0/label
for line in 17:STEP 27:DIR 22:ENABLE 5:LIMIT_CCW 6:LIMIT_CW 13:HOME 26:ESTOP; do
  mkdir $sim/bank0/line${line%%:*}
  echo ${line#*:} >$sim/bank0/line${line%%:*}/name
done
echo 1 >$sim/live
chip=$(cat $sim/bank0/chip_name)
lines=/sys/devices/platform/$(cat $sim/dev_name)/$chip
# Switches open (the inputs are active-low) and ENABLE pulled to "disabled", as on the rig.
for offset in 5 6 13 26 22; do echo pull-up >$lines/sim_gpio$offset/pull; done

mount --rbind /dev /host/dev
mount -t proc proc /host/proc
mount --rbind /sys /host/sys
mount -t tracefs tracefs /host/sys/kernel/tracing
mount -t debugfs debugfs /host/sys/kernel/debug
env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
  KERNEL_RIG_SIM=$lines KERNEL_RIG_CHIP=$chip \
  chroot /host /bin/bash -c "$(cat /state/command)" >/state/stdout 2>/state/stderr </dev/null
status=$?
trap - EXIT
done_with $status
