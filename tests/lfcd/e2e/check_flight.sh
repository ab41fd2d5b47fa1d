#!/usr/bin/env bash
# check_flight.sh BIN_DIR OUT_DIR KIND: one SIL flight (sil-flight.sh) of
# config/sim-scenarios/experiment_arc_sil (the experiment's arc at 2.5 x the leader speed, 30 s)
# and its assertions. KIND:
#   normal         the arc past the obstacle (beyond its detection zone), no collision, landed,
#                  touchdown < 0.5 m/s, no heap allocation in the four RT loops (deadline misses
#                  are reported, not asserted: a timing figure of a shared machine); meanwhile bad
#                  input on every boundary: random extended CAN frames (cangen), a burst of NaN
#                  mocap and a mocap jump, out-of-range and not-allowed commands, all rejected
#                  with a reason while the mission goes on
#   mocap_cut      mocap cut for good 10 s into the mission: blind descent, motors stopped on the
#                  ground, touchdown < 0.5 m/s
#   esc_lost       ESC 0 (node 20) goes silent 8 s into the mission: lfcd lands (the shipped
#                  esc_failure_action) and disarms, touchdown < 0.5 m/s
#   kill           a kill command 5 s into the mission: from the daemon's receipt of the
#                  command, no non-zero command on vcan0 after 20 ms (candump -L, kernel stamps)
#   daemon_killed  SIGKILL to lfcd in HOLD: every simulated ESC reports 0 % power within its
#                  200 ms command timeout plus one 100 ms esc.Status period and 100 ms of slack
#   sim_restart    lfc-sim killed on the ground and started again: lfcd stays up, reports mocap
#                  and the flight controller lost and back, refuses to arm meanwhile, then flies
#   body_obstacle  config/sim-scenarios/hover_moving_body_sil instead: a hover while a column
#                  crosses 0.4 m from the hover point, seen by lfcd ONLY as a mocap body
#                  (LFC_SIL_OBSTACLES=bodies: lfcd reads dds.obstacles.source bodies, lfc-sim
#                  publishes no ObstacleArray): clearance above the vehicle's body radius, the
#                  vehicle moved aside from the hover point (> 0.2 m), landed, touchdown < 0.5
#                  m/s, no heap allocation in the RT loops; the body received and accepted
#                  (lfcd's stats and log), no array published or taken, lfcd's own view of the
#                  obstacle (trajectory.csv) moving with it, the avoidance field active (V_ob),
#                  and the body dropped with one log line when its poses stop after the mission
set -uo pipefail
bin=$1 out=$2 kind=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"; mkdir -p "$out"
export LFC_SIL_SCENARIO=experiment_arc_sil
case "$kind" in
  normal) LFC_SIL_NOISE=1 "$here/sil-flight.sh" "$bin" "$out" ;;
  mocap_cut) LFC_SIL_FAULT="mocap_dropout" LFC_SIL_FAULT_AT_S=10 "$here/sil-flight.sh" "$bin" "$out" ;;
  esc_lost) LFC_SIL_FAULT="silent_node 20" LFC_SIL_FAULT_AT_S=8 "$here/sil-flight.sh" "$bin" "$out" ;;
  kill) LFC_SIL_END=kill LFC_SIL_BUS_LOG=1 "$here/sil-flight.sh" "$bin" "$out" ;;
  daemon_killed) LFC_SIL_END=kill_daemon LFC_SIL_BUS_LOG=1 "$here/sil-flight.sh" "$bin" "$out" ;;
  sim_restart) LFC_SIL_END=sim_restart "$here/sil-flight.sh" "$bin" "$out" ;;
  body_obstacle) LFC_SIL_SCENARIO=hover_moving_body_sil LFC_SIL_OBSTACLES=bodies "$here/sil-flight.sh" "$bin" "$out" ;;
  *) echo "unknown kind $kind" >&2; exit 2 ;;
esac
rc=$?
fail=0
check() { if eval "$2"; then echo "PASS: $1"; else echo "FAIL: $1"; fail=1; fi; }
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 < b + 0) }'; }
s="$out/sim_summary.json" d="$out/lfcd_stats.json"
check "flight sequence ran (rc=$rc)" "[ $rc = 0 ]"
check "simulator summary written" "[ -f $s ]"
[ -f "$s" ] || { tail -40 "$out/commands.log" "$out/lfcd.log" "$out/sim.log"; exit 1; }
check "vehicle flew" "[ \"\$(jq .airborne $s)\" = true ]"
check "no collision (min clearance $(jq .min_clearance_m $s) m)" "[ \"\$(jq .collision $s)\" = false ]"
if [ "$kind" != daemon_killed ]; then
  check "daemon statistics written" "[ -f $d ]"
  [ -f "$d" ] || { tail -40 "$out/lfcd.log"; exit 1; }
  check "no heap allocation in the RT loops ($(jq .alloc_guard.violations $d))" "[ \"\$(jq .alloc_guard.violations $d)\" = 0 ]"
  echo "deadline misses: $(jq .deadline_misses $d); mocap-to-CAN latency us: $(jq -c .mocap_to_can_latency_us $d)"
fi
landing_checks() {
  check "landed, motors stopped" "[ \"\$(jq .landed $s)\" = true ] && [ \"\$(jq .motors_stopped $s)\" = true ]"
  check "touchdown $(jq .last_touchdown_speed_mps $s) m/s < 0.5" "lt \$(jq .last_touchdown_speed_mps $s) 0.5"
  check "daemon ended DISARMED" "[ \"\$(jq -r .final_state $d)\" = DISARMED ]"
}
# decoded transfers on the bus, with capture times (lfc-can exits 1 on cangen's foreign frames)
bus_json() { "$bin/lfc-can" decode --stamps "$out/bus.log" 2>/dev/null; true; }
# wall-clock epoch seconds of an lfcd log line's HH:MM:SS.mmm stamp (the flight ran today)
log_epoch() { date -d "$(date +%F) $1" +%s.%N; }
case "$kind" in
  normal)
    landing_checks
    # Deadline misses are a timing figure of the machine the flight ran on (the guest's one CPU
    # shares the host's): reported above, never a pass/fail criterion. An unloaded guest flies
    # this at 0; the miss failsafe itself is tested in tests/flight.
    check "mission flown" "[ \"\$(jq .mission.flown $d)\" = true ]"
    # Past the obstacle at (-1.425, -0.02) m: airborne (column on_ground = 0) south of its 0.75 m
    # detection zone, y < -0.77 m (the arc ends at y = -0.98 m).
    min_y=$(awk -F, 'NR > 1 && $16 == 0 && ($3 < m || m == "") {m = $3} END {print (m == "" ? 99 : m)}' "$out/sim_trajectory.csv")
    check "flew past the obstacle (min airborne y $min_y m < -0.77)" "lt $min_y -0.77"
    check "NaN mocap samples rejected ($(jq .mocap.rejected_nan $d))" "[ \"\$(jq .mocap.rejected_nan $d)\" -gt 0 ]"
    check "mocap jump rejected ($(jq .mocap.rejected_jump $d))" "[ \"\$(jq .mocap.rejected_jump $d)\" -gt 0 ]"
    check "random CAN frames refused and counted ($(jq -c .can $d))" "[ \$(jq '.can.rx_malformed + .can.rx_foreign' $d) -gt 0 ]"
    check "out-of-range takeoff rejected with its reason" "grep -q 'rejected: altitude_m 9 is outside' $out/commands.out"
    check "unknown command kind rejected with its reason" "grep -q 'rejected: unknown command kind 77' $out/commands.out"
    check "unknown trajectory rejected with its reason" "grep -q \"rejected: unknown trajectory 'no_such_trajectory'\" $out/commands.out"
    check "arm while flying rejected with its reason" "grep -q 'rejected: only allowed when DISARMED' $out/commands.out"
    ;;
  body_obstacle)
    landing_checks
    check "mission flown" "[ \"\$(jq .mission.flown $d)\" = true ]"
    clearance=$(jq .min_clearance_m $s) radius=$(jq .body_radius_m $s)
    check "clearance $clearance m stayed above the body radius $radius m" "lt $radius $clearance"
    # The encounter happened and was avoided: held at the hover point the vehicle would keep only
    # 0.05 m of clearance (the column's axis passes 0.4 m from it); it moved aside instead
    # (lfc-scenario offline, same scenario: max deviation 0.45 m, min clearance 0.49 m).
    deviation=$(jq .mission.max_deviation_m $d)
    check "moved aside from the hover point (max deviation $deviation m > 0.2)" "lt 0.2 $deviation"
    own=$(jq .mission.min_clearance_m $d)
    check "lfcd's mission saw the body: its own min clearance to it $own m (< 1; 1e9 with no obstacle)" "lt $own 1"
    check "seen only as a body: lfcd read source $(jq -r .obstacles.source $d)" "[ \"\$(jq -r .obstacles.source $d)\" = bodies ]"
    check "no ObstacleArray published ($(jq .obstacle_arrays_published $s)) or taken ($(jq .obstacles.arrays_accepted $d))" \
      "[ \"\$(jq .obstacle_arrays_published $s)\" = 0 ] && [ \"\$(jq .obstacles.arrays_accepted $d)\" = 0 ]"
    accepted=$(jq '.obstacles.bodies[0].accepted // 0' $d)
    check "body 1 poses accepted by lfcd ($accepted of $(jq .obstacle_body_poses_published $s) published)" "[ $accepted -gt 1000 ]"
    check "body reception logged" "grep -q 'obstacles: body 1 (rt/vrpn_mocap/obstacle1/pose) receiving' $out/lfcd.log"
    # lfcd's own view of obstacle 0 (trajectory.csv obs0_x_m, column 20) while flying: the body's
    # track, from x = 1.5 m past the hover point, not a constant.
    obs_x=$(awk -F, 'NR > 1 { if (mn == "" || $20 < mn) mn = $20; if (mx == "" || $20 > mx) mx = $20 } END { print mn + 0, mx + 0 }' "$out/trajectory.csv")
    check "lfcd's obstacle moved with the body (x from ${obs_x% *} to ${obs_x#* } m)" "lt ${obs_x% *} -0.5 && lt 1.0 ${obs_x#* }"
    vob=$(awk -F, 'NR > 1 { v = sqrt($17 * $17 + $18 * $18 + $19 * $19); if (v > m) m = v } END { print m + 0 }' "$out/trajectory.csv")
    check "the avoidance field acted (max |V_ob| $vob m/s > 0.05)" "lt 0.05 $vob"
    check "the silent body dropped with one log line ($(grep -c 'dropped: no pose for' $out/lfcd.log))" \
      "[ \"\$(grep -c 'obstacles: body 1 (rt/vrpn_mocap/obstacle1/pose) dropped: no pose for' $out/lfcd.log)\" = 1 ]"
    ;;
  sim_restart)
    landing_checks
    check "mocap loss reported" "grep -q 'mocap lost: no sample for' $out/lfcd.log"
    check "flight controller loss reported" "grep -q 'CAN: flight controller offline' $out/lfcd.log"
    check "arming refused while the vehicle was gone" "grep -q 'arm rejected as expected' $out/commands.log"
    check "recovery reported" "grep -q 'mocap back at' $out/lfcd.log"
    check "flew after the simulator came back" "grep -q 'takeoff complete: HOLD' $out/commands.log"
    ;;
  mocap_cut)
    landing_checks
    check "mocap-lost failsafe tripped" "grep -q 'mocap lost, blind descent' $out/lfcd.log"
    check "blind landing completed" "grep -q 'blind landing complete' $out/lfcd.log"
    ;;
  esc_lost)
    landing_checks
    check "ESC loss reported" "grep -qE 'CAN: ESCs offline' $out/lfcd.log"
    check "ESC failsafe landed the vehicle" "grep -qE 'transition [A-Z]+ -> LAND: .*ESC' $out/lfcd.log"
    ;;
  kill)
    check "kill accepted, daemon KILLED" "grep -qE 'transition [A-Z]+ -> KILLED' $out/lfcd.log"
    t_line=$(grep -m1 'command kill (id' "$out/lfcd.log" | awk '{print $1}')
    t_kill=$(log_epoch "$t_line")
    bus_json | jq -c --argjson t "$t_kill" 'select(.src == 100 and .t > $t)' > "$out/after_kill.jsonl"
    live=$(jq -c --argjson t "$t_kill" 'select(.t > $t + 0.020 and ((.type == "lfc.AttitudeSetpoint" and (.armed or .thrust > 0))
             or (.type == "uavcan.equipment.esc.RawCommand" and any(.cmd[]; . != 0))))' "$out/after_kill.jsonl" | wc -l)
    first_stop=$(jq -r --argjson t "$t_kill" 'select(.type == "lfc.AttitudeSetpoint" and (.armed | not)) | (.t - $t) * 1000' "$out/after_kill.jsonl" | head -1)
    echo "kill received at $t_line; first stop setpoint on the bus after ${first_stop:-none} ms; $(wc -l < "$out/after_kill.jsonl") lfcd transfers after it"
    check "stop commands on the bus after the kill" "[ -n \"$first_stop\" ]"
    check "no non-zero command on the bus 20 ms after the kill ($live found)" "[ $live = 0 ]"
    ;;
  daemon_killed)
    # shellcheck disable=SC1091
    . "$out/events.env"
    json=$(bus_json)
    t_last=$(jq -s --argjson k "$daemon_killed_s" '[.[] | select(.src == 100 and .t <= $k + 1)] | last | .t' <<< "$json")
    stop_s=$(jq -s --argjson t "$t_last" '[range(0; 4) as $i | [.[] | select(.type == "uavcan.equipment.esc.Status" and .esc_index == $i
             and .t > $t and .power_rating_pct == 0)] | first | .t] | if any(. == null) then null else (max - $t) end' <<< "$json")
    echo "lfcd's last frame at $t_last; every ESC at 0 % power $stop_s s later"
    check "the daemon was gone from the bus" "[ \"\$(jq -s --argjson t $t_last '[.[] | select(.src == 100 and .t > \$t)] | length' <<< \"\$json\")\" = 0 ]"
    check "ESCs stopped within their timeout (${stop_s} s <= 0.2 + 0.1 + 0.1)" "[ \"$stop_s\" != null ] && lt $stop_s 0.4"
    check "simulated motors stopped" "grep -q 'motors driven by none' $out/sim.log"
    ;;
esac
[ $fail = 0 ] || { tail -30 "$out/commands.log"; tail -30 "$out/lfcd.log"; }
exit $fail
