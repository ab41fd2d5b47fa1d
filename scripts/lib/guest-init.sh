#!/bin/sh
# PID 1 of the QEMU test guest booted by scripts/vcan-run, after the initramfs of
# scripts/lib/guest-kernel.sh has mounted the host's / over virtio-9p and switched into it.
# Mounts what the kernel does not, loads the CAN modules of the guest's own kernel (from the
# unpacked package in the cache, seen through 9p), brings up lo, vcan0 and vcan1, runs the job,
# writes its exit status next to it, and powers the guest off.
#
# Kernel command line words read here: lfc_job=DIR (the job folder on the host: cmd.sh in, booted,
# setup-failed and rc out) and lfc_moddir=DIR (lib/modules/<release>/kernel of the guest kernel).
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
exec 2>&1
job= moddir=
off() { sync; echo 0 > /proc/sys/kernel/printk; echo 1 > /proc/sys/kernel/sysrq; echo o > /proc/sysrq-trigger; sleep 30 2>/dev/null; }
fail() { echo "$*" > "$job/setup-failed"; echo "guest-init: $*"; off; }

mount -t proc proc /proc || { echo "guest-init: mount /proc failed"; off; }
for w in $(cat /proc/cmdline); do
  case "$w" in lfc_job=*) job=${w#lfc_job=} ;; lfc_moddir=*) moddir=${w#lfc_moddir=} ;; esac
done
[ -n "$job" ] && [ -d "$job" ] || { echo "guest-init: no job folder (lfc_job=$job)"; off; }
: > "$job/booted"
mount -t sysfs sysfs /sys || fail "mount /sys"
mount -t devtmpfs devtmpfs /dev || fail "mount /dev"
mkdir -p /dev/shm /dev/pts
# FIFOs and sockets cannot live on the 9p root: /dev/shm and /run are the guest's own tmpfs.
mount -t tmpfs -o mode=1777 tmpfs /dev/shm || fail "mount /dev/shm (Fast DDS shared memory, FIFOs)"
mount -t devpts devpts /dev/pts 2>/dev/null
mount -t tmpfs -o mode=755 tmpfs /run || fail "mount /run"
hostname lfc-guest 2>/dev/null

[ -n "$moddir" ] && [ -d "$moddir" ] || fail "no guest kernel modules (lfc_moddir=$moddir)"
for m in net/can/can.ko drivers/net/can/dev/can-dev.ko net/can/can-raw.ko drivers/net/can/vcan.ko \
         net/sched/sch_plug.ko; do
  insmod "$moddir/$m" || fail "insmod $m"
done
# A bridge and veth pairs: several hosts in network namespaces (scripts/fleet). Not needed by
# the CAN tests, so a missing one is said, not fatal.
for m in net/llc/llc.ko net/802/stp.ko net/bridge/bridge.ko drivers/net/veth.ko; do
  [ -f "$moddir/$m" ] && insmod "$moddir/$m" 2>/dev/null || echo "guest-init: $m not loaded (network namespaces joined by a bridge need it)"
done
ip link set lo up || fail "loopback up"
for dev in vcan0 vcan1; do
  { ip link add dev $dev type vcan && ip link set $dev up; } || fail "create $dev"
done
echo "guest-init: $(uname -r), $(nproc) CPUs, vcan0/vcan1 up"

sh "$job/cmd.sh"
echo $? > "$job/rc"
off
