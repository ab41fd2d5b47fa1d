#!/usr/bin/env bash
# check_fault_matrix_doc.sh DOC TEST...: docs/fault-matrix.md names exactly the fault-matrix flights
# that CMake registers (the arguments), each once, and every row names a check_flight.sh kind.
set -uo pipefail
doc=$1; shift
here=$(cd "$(dirname "$0")" && pwd)
fail=0
mapfile -t documented < <(grep -oE '`lfcd\.(e2e|sil)\.(fault|flight)\.[a-z0-9_]+`' "$doc" | tr -d '`' | sort)
mapfile -t registered < <(printf '%s\n' "$@" | sort)
dups=$(printf '%s\n' "${documented[@]}" | uniq -d)
[ -z "$dups" ] || { echo "FAIL: $doc names these tests twice: $dups"; fail=1; }
for t in "${registered[@]}"; do
  grep -qx -- "$t" <<<"$(printf "%s\n" "${documented[@]}")" || { echo "FAIL: $t is registered but has no row in $doc"; fail=1; }
done
for t in "${documented[@]}"; do
  grep -qx -- "$t" <<<"$(printf "%s\n" "${registered[@]}")" || { echo "FAIL: $doc names $t, which is not a registered test"; fail=1; }
  kind=${t##*.}
  grep -qE "^#   $kind( |$)" "$here/e2e/check_flight.sh" || { echo "FAIL: $t: check_flight.sh's header does not describe kind $kind"; fail=1; }
done
[ $fail = 0 ] && echo "PASS: $doc has one row per registered fault flight (${#registered[@]})"
exit $fail
