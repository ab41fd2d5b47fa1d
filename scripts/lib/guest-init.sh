#!/bin/sh
# PID 1 of the user-mode Linux guest started by scripts/vcan-run. The root file system is the
# host's (hostfs); this script mounts what the kernel does not, loads the CAN modules, brings up
# lo, vcan0 and vcan1, runs the job, writes its exit status next to it, and powers off.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
# Tests that scale their load to the guest (tests/lfcd/e2e/sil-flight.sh) look for this.
export LFC_VCAN_GUEST=1
exec 2>&1
job="$LFC_GUEST_JOB"
fail() { echo "$*" > "$job/setup-failed"; echo "guest-init: $*"; poweroff -f; }

: > "$job/booted"
mount -t proc proc /proc || fail "mount /proc"
mount -t sysfs sysfs /sys || fail "mount /sys"
[ -c /dev/null ] || mount -t devtmpfs devtmpfs /dev || fail "mount /dev"
mkdir -p /dev/shm /dev/pts
mount -t tmpfs -o mode=1777 tmpfs /dev/shm || fail "mount /dev/shm (Fast DDS shared memory)"
mount -t devpts devpts /dev/pts 2>/dev/null
mount -t tmpfs tmpfs /run 2>/dev/null
hostname lfc-guest 2>/dev/null

moddir=$(ls -d /usr/lib/uml/modules/*/kernel 2>/dev/null | head -n 1)
[ -n "$moddir" ] || fail "no CAN modules under /usr/lib/uml/modules"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod "$moddir/$m" || fail "insmod $m"
done
ip link set lo up || fail "loopback up"
for dev in vcan0 vcan1; do
  ip link add dev $dev type vcan && ip link set $dev up || fail "create $dev"
done

sh "$job/cmd.sh"
echo $? > "$job/rc"
sync
poweroff -f
