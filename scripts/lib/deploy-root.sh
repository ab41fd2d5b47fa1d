# The minimal Debian 12 root that the deploy stage (tests/deploy/run.sh) installs lfc's package
# into, cached outside the source tree. Source it; it defines functions only.
#
# The root is debootstrapped (--variant=minbase) from a Debian mirror with systemd as init, udev
# (networkd configures a link only once udev has seen it), kmod (the kernel loads vcan through
# modprobe) and iproute2; then apt inside it installs the packages lfc's .deb depends on, so that
# a run's apt installs the package without fetching anything. The cache folder is named after a hash of the
# suite, the mirror and that package list: a new dependency makes a new root, an unchanged list
# reuses the one there. Each run works on a copy (lfc_deploy_root_copy); the cached root is never
# booted.
#
#   LFC_DEPLOY_CACHE    where the cache lives (default /var/cache/lfc/deploy)
#   LFC_DEPLOY_MIRROR   the Debian mirror (default http://deb.debian.org/debian)

LFC_DEPLOY_SUITE=bookworm
LFC_DEPLOY_BASE_PACKAGES="systemd systemd-sysv udev kmod iproute2"

lfc_deploy_cache_root() { printf '%s' "${LFC_DEPLOY_CACHE:-/var/cache/lfc/deploy}"; }
lfc_deploy_mirror() { printf '%s' "${LFC_DEPLOY_MIRROR:-http://deb.debian.org/debian}"; }

# lfc_deploy_depends_names DEB: the package names of DEB's Depends (first of each alternative,
# no versions), one a line, sorted.
lfc_deploy_depends_names() {
  dpkg-deb -f "$1" Depends | tr ',' '\n' | sed -e 's/|.*//' -e 's/(.*)//' -e 's/[[:space:]]//g' -e 's/:any$//' |
    grep -v '^$' | sort -u
}

# lfc_deploy_root_prepare PACKAGE...: makes sure the cache holds a root with the base packages and
# PACKAGE... installed; prints its folder. Errors name what failed and go to stderr.
lfc_deploy_root_prepare() {
  local packages key dir tmp mirror
  mirror=$(lfc_deploy_mirror)
  packages="$LFC_DEPLOY_BASE_PACKAGES + $*"
  key=$(printf '%s\n%s\n%s\n' "$LFC_DEPLOY_SUITE" "$mirror" "$packages" | sha256sum | cut -c1-16)
  dir="$(lfc_deploy_cache_root)/root-$key"
  if [ -f "$dir/ready" ]; then printf '%s' "$dir"; return 0; fi

  command -v debootstrap >/dev/null || { echo "deploy root: debootstrap is missing (apt-get install debootstrap)" >&2; return 1; }
  [ "$(id -u)" -eq 0 ] || { echo "deploy root: debootstrap needs root" >&2; return 1; }
  mkdir -p "$(lfc_deploy_cache_root)" || return 1
  tmp=$(mktemp -d "$(lfc_deploy_cache_root)/.prepare.XXXXXX") || return 1
  echo "deploy root: debootstrap $LFC_DEPLOY_SUITE from $mirror with $LFC_DEPLOY_BASE_PACKAGES, then apt-get install $* (into $dir)" >&2
  if ! debootstrap --variant=minbase --include="${LFC_DEPLOY_BASE_PACKAGES// /,}" "$LFC_DEPLOY_SUITE" "$tmp/root" "$mirror" \
       > "$tmp/debootstrap.log" 2>&1; then
    _lfc_deploy_prepare_failed "$tmp" "debootstrap $LFC_DEPLOY_SUITE $mirror"; return 1
  fi
  # apt inside the root: it resolves what debootstrap cannot (virtual packages such as
  # libspdlog1.10-fmt9, which dpkg-shlibdeps names).
  if [ $# -gt 0 ] && ! DEBIAN_FRONTEND=noninteractive chroot "$tmp/root" apt-get install -y -q --no-install-recommends "$@" \
       >> "$tmp/debootstrap.log" 2>&1; then
    _lfc_deploy_prepare_failed "$tmp" "apt-get install $* inside the root"; return 1
  fi
  # The downloaded .debs are of no further use; apt's lists stay empty (nothing is fetched later).
  rm -rf "$tmp/root/var/cache/apt/archives/"*.deb
  rm -rf "$dir"
  mv "$tmp/root" "$dir" || return 1
  printf 'suite=%s\nmirror=%s\npackages=%s\n' "$LFC_DEPLOY_SUITE" "$mirror" "$packages" > "$dir/ready"
  mv "$tmp/debootstrap.log" "$dir.debootstrap.log"
  rm -rf "$tmp"
  # Roots of other package lists are of no further use.
  local old
  for old in "$(lfc_deploy_cache_root)"/root-*; do
    [ "$old" = "$dir" ] || [ ! -f "$old/ready" ] || rm -rf "$old" "$old.debootstrap.log"
  done
  printf '%s' "$dir"
}

# _lfc_deploy_prepare_failed TMP WHAT: says what failed with the end of its log, keeps the log
# beside the cache and removes the half-made root.
_lfc_deploy_prepare_failed() {
  local log
  log="$(lfc_deploy_cache_root)/failed.debootstrap.log"
  mv "$1/debootstrap.log" "$log"
  echo "deploy root: $2 failed; the end of its log ($log):" >&2
  tail -n 15 "$log" >&2
  rm -rf "$1"
}

# lfc_deploy_root_copy CACHED TARGET: TARGET becomes a fresh copy of the cached root (less its
# ready marker).
lfc_deploy_root_copy() {
  rm -rf "$2" && mkdir -p "$(dirname "$2")" && cp -a "$1" "$2" && rm -f "$2/ready" ||
    { echo "deploy root: copying $1 to $2 failed" >&2; return 1; }
}
