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
  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "PASS: $case_name"
