#!/usr/bin/env bash
# vcan_run_test.sh CASE BUILD_DIR: one self-test of scripts/vcan-run. The harness must carry the
# command's exit status back exactly and must fail loudly on zero tests or a timeout.
set -u
run=$(cd "$(dirname "$0")/../.." && pwd)/scripts/vcan-run
case_name=$1
build_dir=${2:-}
expect_rc() {  # expect_rc WANT COMMAND...
  local want=$1; shift
  local out rc
  out=$("$@" 2>&1); rc=$?
  printf '%s\n' "$out" | tail -n 20
  [ "$rc" -eq "$want" ] || { echo "FAIL: exit $rc, wanted $want"; exit 1; }
  LAST_OUT=$out
}
case "$case_name" in
  environment)
    expect_rc 0 "$run" --timeout 120 -- sh -c 'ip link show vcan0 >/dev/null && ip link show vcan1 >/dev/null && ip link show lo | grep -q UP && test -r /proc/self/status && test -d /sys/class/net && touch /dev/shm/lfc-probe && rm /dev/shm/lfc-probe' ;;
  exit_status)
    expect_rc 42 "$run" --timeout 120 -- sh -c 'exit 42' ;;
  zero_tests)
    expect_rc 8 "$run" --timeout 120 -- ctest --test-dir "$build_dir" -L no-such-label --no-tests=error
    printf '%s' "$LAST_OUT" | grep -q 'No tests were found' || { echo "FAIL: ctest did not report zero tests"; exit 1; } ;;
  timeout)
    out=$("$run" --timeout 8 -- sleep 60 2>&1); rc=$?
    printf '%s\n' "$out" | tail -n 5
    [ "$rc" -eq 125 ] || [ "$rc" -eq 124 ] || { echo "FAIL: a timeout gave exit $rc"; exit 1; } ;;
  kernel_cache)
    # The guest kernel is fetched into the cache once, reused as it is, and made again (with
    # older versions of its flavour removed) only when its folder is not complete.
    . "$(dirname "$run")/lib/guest-kernel.sh"
    export LFC_GUEST_CACHE
    LFC_GUEST_CACHE=$(mktemp -d /tmp/lfc-guest-cache.XXXXXX)
    trap 'rm -rf "$LFC_GUEST_CACHE"' EXIT
    dir=$(lfc_guest_prepare generic 2>"$LFC_GUEST_CACHE/log1") || { cat "$LFC_GUEST_CACHE/log1"; echo "FAIL: prepare"; exit 1; }
    grep -q 'preparing' "$LFC_GUEST_CACHE/log1" || { echo "FAIL: an empty cache was not filled"; exit 1; }
    for f in vmlinuz initrd.img ready kernel-release; do [ -s "$dir/$f" ] || { echo "FAIL: $dir/$f missing"; exit 1; }; done
    [ -f "$dir/lib/modules/$(cat "$dir/kernel-release")/kernel/drivers/net/can/vcan.ko" ] || { echo "FAIL: no vcan.ko"; exit 1; }
    case "$dir" in *"/$(lfc_guest_kernel_package generic)_"*) ;; *) echo "FAIL: $dir is not named after the package"; exit 1 ;; esac
    again=$(lfc_guest_prepare generic 2>"$LFC_GUEST_CACHE/log2")
    [ "$again" = "$dir" ] && ! grep -q 'preparing' "$LFC_GUEST_CACHE/log2" || { echo "FAIL: a complete cache was not reused"; exit 1; }
    old="$LFC_GUEST_CACHE/linux-image-6.1.0-1-amd64_6.1.1-1"
    mkdir -p "$old" && : > "$old/ready"
    rm "$dir/ready"
    third=$(lfc_guest_prepare generic 2>"$LFC_GUEST_CACHE/log3")
    [ "$third" = "$dir" ] && grep -q 'preparing' "$LFC_GUEST_CACHE/log3" || { echo "FAIL: an incomplete folder was not made again"; exit 1; }
    [ ! -e "$old" ] || { echo "FAIL: the older version was kept"; exit 1; }
    [ -f "$dir/ready" ] || { echo "FAIL: not complete after the rebuild"; exit 1; } ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "PASS: $case_name"
