# The QEMU test guest's kernel and initramfs, cached outside the source tree.
# Source it; it defines functions only. Used by scripts/vcan-run (and so by scripts/test and
# scripts/demo, which boot the guest through it).
#
# The kernel is Debian's own: the image that the metapackage linux-image-amd64 (generic) or
# linux-image-rt-amd64 (PREEMPT_RT) depends on, fetched with `apt-get download` and unpacked with
# `dpkg-deb -x`; nothing is installed into the host's /boot or /lib/modules. The cache folder is
# named after the package and its version, so a kernel update (a new 6.1.0-NN) makes a new one
# and an unchanged one is reused as it is.
#
#   LFC_GUEST_CACHE   where the cache lives (default ${XDG_CACHE_HOME:-$HOME/.cache}/lfc/guest)

lfc_guest_cache_root() {
  printf '%s' "${LFC_GUEST_CACHE:-${XDG_CACHE_HOME:-${HOME:-/root}/.cache}/lfc/guest}"
}

# The modules the initramfs loads, in this order, to mount the host's root over virtio-9p.
LFC_GUEST_BOOT_MODULES="drivers/virtio/virtio_ring.ko drivers/virtio/virtio.ko
drivers/virtio/virtio_pci_legacy_dev.ko drivers/virtio/virtio_pci_modern_dev.ko
drivers/virtio/virtio_pci.ko fs/netfs/netfs.ko fs/fscache/fscache.ko net/9p/9pnet.ko
net/9p/9pnet_virtio.ko fs/9p/9p.ko"

# lfc_guest_kernel_package generic|rt: prints the linux-image package the metapackage depends on.
lfc_guest_kernel_package() {
  local meta
  case "$1" in
    generic) meta=linux-image-amd64 ;;
    rt) meta=linux-image-rt-amd64 ;;
    *) echo "guest kernel: unknown flavour '$1' (generic or rt)" >&2; return 1 ;;
  esac
  apt-cache depends "$meta" 2>/dev/null | awk '/Depends: linux-image-[0-9]/ { print $2; exit }'
}

# lfc_guest_boot CACHE TIMEOUT CPUS MEM ROOT WORDS: boots the kernel and initramfs of CACHE (from
# lfc_guest_prepare) under QEMU TCG with the folder ROOT as the guest's root over virtio-9p, and
# WORDS after the console words on the kernel command line (lfc_init=SCRIPT: the guest's init, a
# shell script inside ROOT). The serial console is stdout, with LF line ends. Returns QEMU's exit
# status: 124 or 137 when TIMEOUT seconds ran out.
lfc_guest_boot() {
  local cache=$1 timeout_s=$2 cpus=$3 mem=$4 root=$5 words=$6
  timeout --kill-after=10 "$timeout_s" qemu-system-x86_64 -accel tcg,thread=multi -cpu max -smp "$cpus" -m "$mem" \
    -display none -vga none -serial stdio -monitor none -no-reboot -nic none \
    -kernel "$cache/vmlinuz" -initrd "$cache/initrd.img" \
    -virtfs "local,path=$root,mount_tag=hostroot,security_model=passthrough,multidevs=remap,id=hostroot" \
    -append "console=ttyS0 quiet loglevel=0 panic=-1 $words" \
    </dev/null | sed -u -e 's/\r$//' -e '/sysrq: Power Off/d'
  return "${PIPESTATUS[0]}"
}

# _lfc_guest_resolve generic|rt: sets LFC_GUEST_PKG and LFC_GUEST_VERSION from apt's lists.
_lfc_guest_resolve() {
  LFC_GUEST_PKG=$(lfc_guest_kernel_package "$1") || return 1
  [ -n "$LFC_GUEST_PKG" ] || return 1
  LFC_GUEST_VERSION=$(apt-cache policy "$LFC_GUEST_PKG" 2>/dev/null | awk '/Candidate:/ { print $2; exit }')
  [ -n "$LFC_GUEST_VERSION" ] && [ "$LFC_GUEST_VERSION" != "(none)" ]
}

# lfc_guest_prepare generic|rt: makes sure the cache holds the kernel and initramfs of the
# current package version; prints the cache folder. Errors name what failed and go to stderr.
lfc_guest_prepare() {
  local flavour=$1 pkg version dir tmp
  _lfc_guest_resolve "$flavour" || {
    # Package lists missing or stale: refresh them once (as root) and ask again.
    [ "$(id -u)" -eq 0 ] && echo "guest kernel: refreshing the package lists (apt-get update)" >&2 &&
      apt-get update -q >/dev/null 2>&1 && _lfc_guest_resolve "$flavour"
  } || { echo "guest kernel: apt knows no $flavour kernel package (apt-get update, as root)" >&2; return 1; }
  pkg=$LFC_GUEST_PKG version=$LFC_GUEST_VERSION
  dir="$(lfc_guest_cache_root)/${pkg}_${version//:/%}"
  if [ -f "$dir/ready" ]; then printf '%s' "$dir"; return 0; fi

  echo "guest kernel: preparing $pkg $version in $dir" >&2
  dpkg-query -W -f='${Status}' busybox-static 2>/dev/null | grep -q 'install ok installed' && [ -x /bin/busybox ] ||
    { echo "guest kernel: the static /bin/busybox is missing (apt-get install busybox-static)" >&2; return 1; }
  command -v cpio >/dev/null || { echo "guest kernel: cpio is missing (apt-get install cpio)" >&2; return 1; }
  mkdir -p "$(lfc_guest_cache_root)" || return 1
  tmp=$(mktemp -d "$(lfc_guest_cache_root)/.prepare.XXXXXX") || return 1
  local rc=0
  _lfc_guest_build "$flavour" "$pkg" "$version" "$dir" "$tmp" || rc=$?
  rm -rf "$tmp"
  [ $rc -eq 0 ] && printf '%s' "$dir"
  return $rc
}

# _lfc_guest_build FLAVOUR PKG VERSION DIR TMP: fetches, unpacks and packs into DIR (via TMP).
_lfc_guest_build() {
  local flavour=$1 pkg=$2 version=$3 dir=$4 tmp=$5
  (cd "$tmp" && apt-get download -q "$pkg=$version" >/dev/null 2>"$tmp/download.err") ||
    { echo "guest kernel: apt-get download $pkg=$version failed: $(tail -n 3 "$tmp/download.err")" >&2; return 1; }
  dpkg-deb -x "$tmp"/"$pkg"_*.deb "$tmp/tree" ||
    { echo "guest kernel: dpkg-deb -x of $pkg failed" >&2; return 1; }
  rm -f "$tmp"/*.deb

  local kver vmlinuz moddir
  vmlinuz=$(ls "$tmp"/tree/boot/vmlinuz-* 2>/dev/null | head -n 1)
  [ -n "$vmlinuz" ] || { echo "guest kernel: $pkg holds no boot/vmlinuz-*" >&2; return 1; }
  kver=${vmlinuz##*/vmlinuz-}
  moddir="$tmp/tree/lib/modules/$kver"
  [ -d "$moddir/kernel" ] || { echo "guest kernel: $pkg holds no lib/modules/$kver/kernel" >&2; return 1; }

  # The initramfs: busybox, the boot modules, and an init that mounts the host's / over 9p.
  local ird="$tmp/initramfs" m
  mkdir -p "$ird"/bin "$ird"/mnt "$ird"/proc "$ird"/sys "$ird"/dev "$ird"/modules
  cp /bin/busybox "$ird/bin/busybox"
  for m in $LFC_GUEST_BOOT_MODULES; do
    if [ -f "$moddir/kernel/$m" ]; then
      cp "$moddir/kernel/$m" "$ird/modules/"
    elif ! grep -qx "kernel/$m" "$moddir/modules.builtin" 2>/dev/null; then
      echo "guest kernel: $pkg has $m neither as a module nor built in" >&2; return 1
    fi
  done
  {
    echo '#!/bin/busybox sh'
    echo '# initramfs of the lfc test guest (scripts/lib/guest-kernel.sh): mounts the host root over 9p.'
    echo '/bin/busybox --install -s /bin'
    echo 'export PATH=/bin'
    echo 'mount -t proc proc /proc; mount -t sysfs sysfs /sys; mount -t devtmpfs devtmpfs /dev'
    echo 'say() { echo "lfc-initramfs: $*" > /dev/console; }'
    echo 'halt_now() { echo 1 > /proc/sys/kernel/sysrq; echo o > /proc/sysrq-trigger; sleep 10; }'
    echo 'for m in' "$(for m in $LFC_GUEST_BOOT_MODULES; do printf '%s ' "${m##*/}"; done)" '; do'
    echo '  [ -f /modules/$m ] || continue'
    echo '  insmod /modules/$m || { say "insmod $m failed"; halt_now; }'
    echo 'done'
    echo 'init=; for w in $(cat /proc/cmdline); do case "$w" in lfc_init=*) init=${w#lfc_init=} ;; esac; done'
    echo 'mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose hostroot /mnt ||'
    echo '  { say "mounting the host root over 9p failed"; halt_now; }'
    echo '[ -n "$init" ] && [ -f "/mnt$init" ] || { say "no guest init (lfc_init=$init)"; halt_now; }'
    echo 'umount /proc /sys /dev'
    echo 'exec switch_root /mnt /bin/sh "$init"'
  } > "$ird/init"
  chmod 755 "$ird/init"
  (cd "$ird" && find . | cpio -o -H newc --quiet | gzip -1) > "$tmp/initrd.img" ||
    { echo "guest kernel: packing the initramfs failed" >&2; return 1; }

  rm -rf "$dir"
  mkdir -p "$dir"
  mv "$vmlinuz" "$dir/vmlinuz"
  mv "$tmp/initrd.img" "$dir/initrd.img"
  mkdir -p "$dir/lib/modules"
  mv "$moddir" "$dir/lib/modules/$kver"
  printf '%s\n' "$kver" > "$dir/kernel-release"
  printf 'package=%s\nversion=%s\nkernel=%s\n' "$pkg" "$version" "$kver" > "$dir/ready"
  # Older versions of the same flavour are of no further use.
  local old
  for old in "$(lfc_guest_cache_root)"/"${pkg%%-[0-9]*}"-*; do
    [ "$old" = "$dir" ] && continue
    case "$old" in *-rt-amd64_*) [ "$flavour" = rt ] || continue ;; *) [ "$flavour" = generic ] || continue ;; esac
    [ -f "$old/ready" ] && rm -rf "$old"
  done
  return 0
}
