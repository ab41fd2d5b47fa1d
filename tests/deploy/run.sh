#!/usr/bin/env bash
# tests/deploy/run.sh BUILD_DIR: the deploy stage of scripts/test (issue 20, item 5). Proves the
# Debian package on a real system:
#   1. CPack builds lfc's .deb from BUILD_DIR;
#   2. a minimal Debian 12 root (debootstrap, cached outside the source tree by
#      scripts/lib/deploy-root.sh, keyed on its package list) is copied, and apt inside it installs
#      the .deb with its dependencies;
#   3. the whole root is searched for the checkout's path (the source tree is nowhere in it);
#   4. the root boots in the QEMU test guest (scripts/lib/guest-kernel.sh: Debian's kernel, TCG,
#      the root over virtio-9p) with systemd as PID 1, systemd-networkd bringing vcan0 up from the
#      package's files, and tests/deploy/in-guest.sh checking lfcd under systemd;
#   5. its exit status comes back in the root (var/lib/lfc-deploy-check/rc).
# Exits 0 only when every check passed; a failure to build, install or boot is a failure too.
#
#   LFC_DEPLOY_CACHE    the cache (default /var/cache/lfc/deploy): root-<hash>/ and run/
#   LFC_GUEST_KERNEL    rt (default) or generic
#   LFC_DEPLOY_TIMEOUT  seconds the guest may run (default 600)
set -uo pipefail
build=$(cd "${1:?usage: tests/deploy/run.sh BUILD_DIR}" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
. "$src/scripts/lib/deploy-root.sh"
. "$src/scripts/lib/guest-kernel.sh"
fail() { echo "deploy: FAIL: $*" >&2; exit 1; }
step() { echo "deploy: $* ($(( SECONDS - t_start )) s)"; }
t_start=$SECONDS

[ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap, chroot, files owned by the root's users)"
for tool in cpack debootstrap chroot depmod qemu-system-x86_64; do
  command -v "$tool" >/dev/null || fail "$tool is missing (scripts/packages.txt; lfc_ensure_packages)"
done
work=$(lfc_deploy_cache_root)/run
case "$work/" in "$src"/*) fail "the deploy cache $work lies inside the source tree $src" ;; esac
rm -rf "$work" && mkdir -p "$work/deb" || fail "cannot make $work"

# 1. The package.
(cd "$work/deb" && cpack --config "$build/CPackConfig.cmake" -B "$work/deb" > "$work/cpack.log" 2>&1) ||
  { tail -n 20 "$work/cpack.log" >&2; fail "cpack --config $build/CPackConfig.cmake (log: $work/cpack.log)"; }
deb=$(ls "$work"/deb/lfc_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || fail "cpack made no lfc_*.deb in $work/deb"
step "built $(basename "$deb")"

# 2. The root: the cached one for this package list, copied; the package installed by apt inside.
mapfile -t depends < <(lfc_deploy_depends_names "$deb")
[ ${#depends[@]} -gt 0 ] || fail "$(basename "$deb") depends on nothing (dpkg-shlibdeps did not run?)"
cached=$(lfc_deploy_root_prepare "${depends[@]}") || fail "no Debian 12 root (see above)"
root=$work/root
lfc_deploy_root_copy "$cached" "$root" || fail "no copy of the root"
step "root from $cached"
cp "$deb" "$root/tmp/" || fail "cannot copy the .deb into the root"
if ! DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get install -y -q --no-install-recommends \
       "/tmp/$(basename "$deb")" > "$work/apt.log" 2>&1; then
  tail -n 20 "$work/apt.log" >&2; fail "apt-get install of $(basename "$deb") inside the root (log: $work/apt.log)"
fi
rm -f "$root/tmp/$(basename "$deb")"
chroot "$root" dpkg-query -W -f='${Status}' lfc | grep -q 'install ok installed' || fail "lfc is not installed in the root"
chroot "$root" id lfc > /dev/null || fail "the package's postinst did not create the user lfc"
step "installed with apt inside the root"

# 3. The source tree is nowhere in the root (before anything of the test is added to it).
[ -e "$root$src" ] && fail "the root holds the checkout's path $src"
hits=$(grep -rlF -- "$src" "$root" 2>/dev/null | head -n 5)
[ -z "$hits" ] || fail "files in the root name the checkout $src: ${hits//$root/}"
step "no file in the root names $src"

# 4. What a system administrator does (enable networkd) and what the test adds: its check unit,
# the guest kernel's CAN modules, a volatile journal, an init for the initramfs to start.
cache=$(lfc_guest_prepare "${LFC_GUEST_KERNEL:-rt}") || fail "the guest kernel could not be prepared (see above)"
release=$(cat "$cache/kernel-release")
mods=$root/usr/lib/modules/$release
mkdir -p "$mods/kernel/net" "$mods/kernel/drivers/net" || fail "cannot make $mods"
cp -a "$cache/lib/modules/$release/kernel/net/can" "$mods/kernel/net/" &&
  cp -a "$cache/lib/modules/$release/kernel/drivers/net/can" "$mods/kernel/drivers/net/" &&
  cp "$cache/lib/modules/$release"/modules.{builtin,builtin.modinfo,order} "$mods/" &&
  depmod -b "$root" "$release" || fail "installing the CAN modules of $release into the root"
{
  chroot "$root" systemctl enable -q systemd-networkd.service &&
  # The guest has no network but lo and vcan0 (RequiredForOnline=no): wait-online would wait 2 min.
  chroot "$root" systemctl disable -q systemd-networkd-wait-online.service &&
  chroot "$root" systemctl mask -q serial-getty@ttyS0.service getty@tty1.service
} > "$work/systemctl.log" 2>&1 || { cat "$work/systemctl.log" >&2; fail "systemctl enable/disable inside the root"; }
echo lfc-deploy > "$root/etc/hostname"
mkdir -p "$root/etc/systemd/journald.conf.d" "$root/usr/local/libexec" "$root/usr/local/sbin"
# The journal in /run: journald's memory maps on the 9p root are not what is tested here.
printf '[Journal]\nStorage=volatile\n' > "$root/etc/systemd/journald.conf.d/lfc-deploy.conf"
install -m 755 "$here/in-guest.sh" "$root/usr/local/libexec/lfc-deploy-check"
install -m 644 "$here/lfc-deploy-check.service" "$root/etc/systemd/system/"
chroot "$root" systemctl enable -q lfc-deploy-check.service || fail "enabling lfc-deploy-check.service"
# The initramfs runs `sh INIT` as PID 1 (scripts/lib/guest-kernel.sh): this one becomes systemd.
printf '#!/bin/sh\nexec /lib/systemd/systemd\n' > "$root/usr/local/sbin/lfc-deploy-init"
step "root ready"

# 5. Boot it.
timeout_s=${LFC_DEPLOY_TIMEOUT:-600}
echo "deploy: booting the root ($release, TCG, systemd as PID 1; timeout ${timeout_s}s)"
qemu_rc=0
lfc_guest_boot "$cache" "$timeout_s" 2 2G "$root" \
  "lfc_init=/usr/local/sbin/lfc-deploy-init lfc_source=$src systemd.show_status=0" | tee "$work/console.log" ||
  qemu_rc=${PIPESTATUS[0]}
step "guest off (qemu exit $qemu_rc; console: $work/console.log)"
[ "$qemu_rc" -eq 124 ] || [ "$qemu_rc" -eq 137 ] && fail "the guest timed out after ${timeout_s}s"
[ -f "$root/var/lib/lfc-deploy-check/rc" ] ||
  fail "no result from the guest (did systemd boot and start lfc-deploy-check.service? see $work/console.log)"
rc=$(cat "$root/var/lib/lfc-deploy-check/rc")
[ "$rc" = 0 ] || fail "checks failed inside the guest (see above)"
echo "deploy: passed in $(( SECONDS - t_start )) s"
