#!/bin/sh
# lfc-bench's command-line errors: exit 2 and a message naming the argument and the reason.
# usage: bad_args_test.sh LFC_BENCH
set -u
bench=$1
fail=0
expect() {  # expect MESSAGE ARGS...: exit status 2 and MESSAGE on stderr
  msg=$1
  shift
  err=$("$bench" "$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" != 2 ] || ! printf '%s' "$err" | grep -qF "$msg"; then
    echo "bad_args_test: FAILED: '$*' gave status $rc and: $err (expected status 2 and '$msg')"
    fail=1
  fi
}
expect "lfc-bench: --duration-s: 1 is outside [3, 86400]" --duration-s 1
expect "lfc-bench: --duration-s: 'ten' is not a number" --duration-s ten
expect "lfc-bench: --slice-ms: missing value" --slice-ms
expect "lfc-bench: unknown argument '--fast'" --fast
expect "lfc-bench: --domain: 300 is outside [0, 232]" --domain 300
expect "lfc-bench: bad config: /nonexistent/lfcd.yaml: file not found" --config /nonexistent/lfcd.yaml
expect "lfc-bench: publish: --qos-file and --topic are required" publish --domain 1
expect "lfc-bench: --can-backend: 'vcan' is not one of auto, socketcan, memory" --daemon /bin/true --can-backend vcan
expect "lfc-bench: --can-backend needs --daemon" --can-backend memory
expect "lfc-bench: --vehicle needs --daemon" --vehicle /bin/true
expect "lfc-bench: --vehicle-config needs --vehicle" --daemon /bin/true --vehicle-config config/sim.yaml
expect "lfc-bench: --vehicle with --can-backend memory: lfcd's in-memory bus has no far end" --daemon /bin/true --vehicle /bin/true --can-backend memory
[ "$fail" = 0 ] && echo "bad_args_test: all errors named"
exit "$fail"
