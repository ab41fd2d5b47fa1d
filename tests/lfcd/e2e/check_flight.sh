#!/usr/bin/env bash
# check_flight.sh BIN_DIR OUT_DIR normal|mocap_cut: one SIL flight (sil-flight.sh) and its
# assertions. Both fly config/sim-scenarios/experiment_arc_sil (the experiment's arc at 2.5 x the
# leader speed, 30 s: the test guest must finish well under 3 minutes). normal: the arc past the
# obstacle (beyond its detection zone), no collision, landed, touchdown < 0.5 m/s, no heap
# allocation in the four RT loops. mocap_cut: mocap cut for good 10 s into the mission: the
# daemon descends blind and stops the motors on the ground, touchdown < 0.5 m/s.
set -uo pipefail
bin=$1 out=$2 kind=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"; mkdir -p "$out"
case "$kind" in
  normal) LFC_SIL_SCENARIO=experiment_arc_sil "$here/sil-flight.sh" "$bin" "$out"; rc=$? ;;
  mocap_cut) LFC_SIL_SCENARIO=experiment_arc_sil LFC_SIL_FAULT="mocap_dropout" LFC_SIL_FAULT_AT_S=10 "$here/sil-flight.sh" "$bin" "$out"; rc=$? ;;
  *) echo "unknown kind $kind" >&2; exit 2 ;;
esac
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
s="$out/sim_summary.json" d="$out/lfcd_stats.json"
check "flight sequence ran (rc=$rc)" "[ $rc = 0 ]"
check "statistics written" "[ -f $s ] && [ -f $d ]"
[ -f "$s" ] && [ -f "$d" ] || { cat "$out/commands.log" "$out/lfcd.log" | tail -40; exit 1; }
check "vehicle flew" "[ \"\$(jq .airborne $s)\" = true ]"
check "no collision (min clearance $(jq .min_clearance_m $s) m)" "[ \"\$(jq .collision $s)\" = false ]"
check "landed, motors stopped" "[ \"\$(jq .landed $s)\" = true ] && [ \"\$(jq .motors_stopped $s)\" = true ]"
check "touchdown $(jq .last_touchdown_speed_mps $s) m/s < 0.5" "awk 'BEGIN{exit !($(jq .last_touchdown_speed_mps $s) < 0.5)}'"
check "no heap allocation in the RT loops ($(jq .alloc_guard.violations $d))" "[ \"\$(jq .alloc_guard.violations $d)\" = 0 ]"
check "daemon ended DISARMED" "[ \"\$(jq -r .final_state $d)\" = DISARMED ]"
if [ "$kind" = mocap_cut ]; then
  check "mocap-lost failsafe tripped" "grep -q 'mocap lost, blind descent' $out/lfcd.log"
  check "blind landing completed" "grep -q 'blind landing complete' $out/lfcd.log"
else
  check "mission flown" "[ \"\$(jq .mission.flown $d)\" = true ]"
  # Past the obstacle at (-1.425, -0.02) m: airborne (column on_ground = 0) south of its 0.75 m
  # detection zone, y < -0.77 m (the arc ends at y = -0.98 m).
  min_y=$(awk -F, 'NR > 1 && $16 == 0 && ($3 < m || m == "") {m = $3} END {print (m == "" ? 99 : m)}' "$out/sim_trajectory.csv")
  check "flew past the obstacle (min airborne y $min_y m < -0.77)" "awk 'BEGIN{exit !($min_y < -0.77)}'"
fi
echo "deadline misses: $(jq .deadline_misses $d); mocap-to-CAN latency us: $(jq -c .mocap_to_can_latency_us $d)"
[ $fail = 0 ] || tail -30 "$out/lfcd.log"
exit $fail
