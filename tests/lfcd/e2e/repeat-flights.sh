#!/usr/bin/env bash
# tests/lfcd/e2e/repeat-flights.sh BIN_DIR OUT_DIR RUNS [KIND...]: flies each SIL flight KIND
# (default: all seven of check_flight.sh) RUNS times, one after the other, and prints one line per
# flight and a pass count per kind. Run it where vcan0 exists, e.g.
#   scripts/vcan-run --timeout 7200 -- tests/lfcd/e2e/repeat-flights.sh build/default/bin /tmp/rep 10
# Each run keeps its folder (OUT_DIR/KIND-N); a failed run's check output is in OUT_DIR/KIND-N.txt.
# Exit 0 only when every run of every kind passed. To keep building meanwhile, fly a copy of the
# build's bin/ and share/ together (the programs find their data in BIN_DIR/../share/lfc):
#   mkdir /tmp/snap && cp -a build/default/bin build/default/share /tmp/snap/
set -uo pipefail
bin=$1 out=$2 runs=$3
shift 3
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(normal mocap_cut esc_lost kill daemon_killed sim_restart body_obstacle)
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
declare -A passed
all=0
for ((i = 1; i <= runs; i++)); do
  for k in "${kinds[@]}"; do
    start=$SECONDS
    if "$here/check_flight.sh" "$bin" "$out/$k-$i" "$k" > "$out/$k-$i.txt" 2>&1; then
      r=pass; passed[$k]=$(( ${passed[$k]:-0} + 1 ))
    else
      r=FAIL; all=1
    fi
    d="$out/$k-$i/lfcd_stats.json"
    figures="-"
    [ -f "$d" ] && figures=$(jq -c '{misses: .deadline_misses, wake_max_us: [.threads[].wake_latency_max_us],
      latency_us: .mocap_to_can_latency_us | {p50, p99, max}, final: .final_state}' "$d" 2>/dev/null)
    echo "run $i $k: $r in $((SECONDS - start)) s $figures"
    [ $r = FAIL ] && grep -E '^FAIL' "$out/$k-$i.txt" | sed 's/^/    /'
  done
done
for k in "${kinds[@]}"; do echo "$k: ${passed[$k]:-0} of $runs passed"; done
exit $all
