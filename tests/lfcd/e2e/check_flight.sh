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
#   daemon_killed  SIGKILL to lfcd in HOLD: gone from the bus; the flight controller flies the
#                  last setpoint on for config/sim.yaml's offboard_loss_ms (PX4 COM_OF_LOSS_T), then
#                  descends level by itself and stops its motors at touchdown: ESCs still running
#                  0.5 s after lfcd's last frame, touchdown < 0.5 m/s, never stopped in the air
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
#
# The fault matrix (docs/fault-matrix.md, one row per KIND below; shipped configuration, a 12 s
# mission of the same arc, the fault 4 s into it; every row also asserts no collision and where
# the row lands: touchdown < 0.5 m/s; the motors never stopped in the air unless the row says so):
#   ahrs_150ms      the FC's ahrs.Solution paused 150 ms: a warning and a counter, the mission goes on
#   ahrs_1s         paused 1 s: HOLD (ahrs late) at 0.5 s, the failsafe clears, HOLD stays; landed on command
#   ahrs_5s         paused 5 s: HOLD at 0.5 s, LAND at 1.5 s (ahrs lost), a controlled landing
#   link_200ms      vcan0 down for 200 ms: the FC flies the last setpoint, the mission goes on
#   link_3s         vcan0 down for 3 s: the FC flies the last setpoint 1 s then descends on its
#                   own; lfcd HOLDs (ahrs late), then LANDs (the ESCs' status lost at 1.2 s, or
#                   ahrs lost at 1.5 s); the link back, lfcd lands it under position control
#   link_recreate   vcan0 deleted and re-created: both sockets rebound (link events counted); the
#                   mission goes on, or a graded failsafe lands it (the deletion can stall the
#                   guest's mocap), never a stop in the air
#   fc_silent       the FC silent for good (no NodeStatus, no ahrs): HOLD, LAND, then motors stopped
#                   once NodeStatus is offline and ahrs older than fc_lost_ms (the row that stops)
#   flood_5s        random extended frames at full rate (cangen -g 0) for 5 s: counted and refused;
#                   the FC's frames and mocap delayed with them may HOLD, level or land it
#                   (graded), never a stop in the air
#   mocap_50hz      mocap at 50 Hz from the fault on: degraded but flyable, the mission goes on
#   mocap_jitter    mocap latency jittering 0-30 ms from the fault on: the mission goes on
#   mocap_150ms     mocap cut for 150 ms: level descent while stale, recovered, the mission goes on
#   cpu_hog_300ms   a busy loop at SCHED_FIFO 26 (lfcd's highest) on CPU 0 for 300 ms: flying on
#   ahrs_150ms_motors  output_mode motors (lfcd's own attitude loop, LFC_SIL_OUTPUT_MODE=motors),
#                   the ahrs.Solution paused 150 ms: the loop flies on the mocap orientation once it
#                   is stale (counted cycles), a warning and a counter, the mission goes on
#   ahrs_1s_motors  paused 1 s: on the mocap orientation, HOLD at 0.5 s, HOLD stays; landed on command
#   ahrs_5s_motors  paused 5 s: on the mocap orientation, HOLD at 0.5 s, LAND at 1.5 s, a
#                   controlled landing flown on it; lfcd never stops the motors
#   esc_error_motors  motors mode, ESC 2 reporting errors while its motor runs (lfc-sim esc_errors
#                   2): unhealthy (error_count growing faster than esc_max_error_increase), LAND
#                   (esc_failure_action), landed
#   geofence_push   config/sim-scenarios/fence_push_sil: a hover 0.3 m inside the fence while a
#                   column crosses 0.4 m from it; the avoidance steps the vehicle across the fence:
#                   HOLD at the fence point (geofence breached), LAND after flight.geofence.hold_s
#   kill_takeoff    kill 0.5 s into TAKEOFF: KILLED, motors stopped in the air (the row that says so)
#   kill_land       kill 1 s into LAND: KILLED, motors stopped in the air (the row that says so)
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
  ahrs_150ms|ahrs_1s|ahrs_5s|link_200ms|link_3s|link_recreate|fc_silent|flood_5s|mocap_50hz|mocap_jitter|mocap_150ms|cpu_hog_300ms|\
  ahrs_150ms_motors|ahrs_1s_motors|ahrs_5s_motors|esc_error_motors)
    [[ $kind == *_motors ]] && export LFC_SIL_OUTPUT_MODE=motors
    case "$kind" in
      ahrs_150ms|ahrs_150ms_motors) export LFC_SIL_FAULT="ahrs_pause 0.15" ;;
      ahrs_1s|ahrs_1s_motors) export LFC_SIL_FAULT="ahrs_pause 1" ;;
      ahrs_5s|ahrs_5s_motors) export LFC_SIL_FAULT="ahrs_pause 5" ;;
      esc_error_motors) export LFC_SIL_FAULT="esc_errors 2" ;;
      link_200ms) export LFC_SIL_HOST_FAULT="link_down 0.2" ;;
      link_3s) export LFC_SIL_HOST_FAULT="link_down 3" ;;
      link_recreate) export LFC_SIL_HOST_FAULT="link_recreate" ;;
      fc_silent) export LFC_SIL_FAULT="silent_node 10" ;;
      flood_5s) export LFC_SIL_HOST_FAULT="flood 5" ;;
      mocap_50hz) export LFC_SIL_FAULT="mocap_rate 50" ;;
      mocap_jitter) export LFC_SIL_FAULT="mocap_jitter 30" ;;
      mocap_150ms) export LFC_SIL_FAULT="mocap_dropout 0.15" ;;
      cpu_hog_300ms) export LFC_SIL_HOST_FAULT="cpu_hog 300" ;;
    esac
    case "$kind" in ahrs_1s|ahrs_5s|ahrs_1s_motors|ahrs_5s_motors|link_3s|fc_silent) export LFC_SIL_AFTER_S=7 ;; esac
    LFC_SIL_MISSION_S=12 LFC_SIL_FAULT_AT_S=4 "$here/sil-flight.sh" "$bin" "$out" ;;
  geofence_push) LFC_SIL_SCENARIO=fence_push_sil LFC_SIL_OBSTACLES_CLOCK=command LFC_SIL_AFTER_S=5 \
                   "$here/sil-flight.sh" "$bin" "$out" ;;
  kill_takeoff|kill_land) LFC_SIL_MISSION_S=12 LFC_SIL_END=$kind "$here/sil-flight.sh" "$bin" "$out" ;;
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
# lfcd's onboard log (src/lfcd/logger/): one file, opened by Foxglove's @mcap/core through its
# indexes (tests/mcap/mcap-reader/read.mjs), ROS names and offered_qos_profiles on every
# channel, and every sample each of lfcd's writers published (its own counters, lfcd_stats.json
# "published") in it, none dropped on the way.
onboard_log_checks() {
  local logs=("$out"/flight_logs/*.mcap) reader="$here/../../mcap/mcap-reader" facts="$out/onboard_log.facts"
  check "one onboard log (${logs[*]})" "[ ${#logs[@]} = 1 ] && [ -f \"${logs[0]}\" ]"
  [ -f "${logs[0]}" ] || return 0
  [ -d "$reader/node_modules/@mcap/support" ] || (cd "$reader" && npm ci --no-audit --no-fund >/dev/null 2>&1)
  node "$reader/read.mjs" "${logs[0]}" > "$facts" 2>&1
  check "the onboard log opens through @mcap/core's indexed reader ($(grep -m1 '^indexed ' "$facts"))" \
    "grep -q '^indexed ' $facts && ! grep -q '^error' $facts"
  check "ROS names on every channel" "! awk '\$1 == \"channel\" && \$3 !~ /^\\// { bad = 1 } END { exit !bad }' $facts"
  check "offered_qos_profiles and the DDS name on every channel" \
    "! awk '\$1 == \"channel_meta\" && (\$4 != \"yaml\" || \$3 == \"-\") { bad = 1 } END { exit !bad }' $facts"
  check "metadata names lfc's version and the vehicle" "grep -q '^metadata lfc .*vehicle=' $facts && grep -q 'version=' $facts"
  check "no sample dropped on the way ($(jq -c '[.onboard_log.lanes[].dropped_queue_full]' $d), too large $(jq '[.onboard_log.topics[].too_large] | add' $d))" \
    "[ \"\$(jq '[.onboard_log.lanes[].dropped_queue_full, .onboard_log.topics[].too_large] | add' $d)\" = 0 ]"
  local topic ros id n published
  for topic in $(jq -r '.published | keys[]' "$d"); do
    ros="/${topic#rt/}"
    id=$(awk -v t="$ros" '$1 == "channel" && $3 == t { print $2 }' "$facts")
    n=$(awk -v c="$id" '$1 == "indexed_count" && $2 == c { print $3 }' "$facts")
    published=$(jq --arg t "$topic" '.published[$t]' "$d")
    check "$ros: ${n:-0} of the $published samples lfcd published are in the onboard log" "[ \"${n:-0}\" = $published ] && [ $published -gt 0 ]"
  done
  # lfc-topic export reads it: one CSV row per odom sample published, the metadata beside.
  rm -rf "$out/onboard_csv"
  "$bin/lfc-topic" export "${logs[0]}" --csv "$out/onboard_csv" > "$out/onboard_export.log" 2>&1
  published=$(jq '.published["rt/lfc/odom"]' "$d")
  check "lfc-topic export of the onboard log: $(($(wc -l < "$out/onboard_csv/lfc_odom.csv" 2>/dev/null || echo 1) - 1)) odom rows, metadata.json" \
    "[ \$((\$(wc -l < $out/onboard_csv/lfc_odom.csv) - 1)) = $published ] && jq -e .lfc.vehicle $out/onboard_csv/metadata.json >/dev/null"
}
[ "$kind" != daemon_killed ] && [ -f "$d" ] && onboard_log_checks
landing_checks() {
  check "landed, motors stopped" "[ \"\$(jq .landed $s)\" = true ] && [ \"\$(jq .motors_stopped $s)\" = true ]"
  check "touchdown $(jq .last_touchdown_speed_mps $s) m/s < 0.5" "lt \$(jq .last_touchdown_speed_mps $s) 0.5"
  check "daemon ended DISARMED" "[ \"\$(jq -r .final_state $d)\" = DISARMED ]"
}
# decoded transfers on the bus, with capture times (lfc-can exits 1 on cangen's foreign frames)
bus_json() { "$bin/lfc-can" decode --stamps "$out/bus.log" 2>/dev/null; true; }
# wall-clock epoch seconds of an lfcd log line's HH:MM:SS.mmm stamp (the flight ran today)
log_epoch() { date -d "$(date +%F) $1" +%s.%N; }
no_stop_in_air() {
  check "motors never stopped in the air ($(jq .motor_stops_in_air $s) stops)" "[ \"\$(jq .motor_stops_in_air $s)\" = 0 ]"
}
stopped_in_air() {
  check "motors stopped in the air ($(jq .motor_stops_in_air $s) stops, at up to $(jq .max_motor_stop_height_m $s) m)" \
    "[ \"\$(jq .motor_stops_in_air $s)\" -ge 1 ]"
}
logged() {  # logged WHAT REGEX: lfcd logged a line matching REGEX (no eval: REGEX may hold quotes)
  if grep -qE -- "$2" "$out/lfcd.log"; then echo "PASS: $1"; else echo "FAIL: $1 (no line matches: $2)"; fail=1; fi
}
not_logged() {
  if ! grep -qE -- "$2" "$out/lfcd.log"; then echo "PASS: $1"; else echo "FAIL: $1 ($(grep -m1 -E -- "$2" "$out/lfcd.log"))"; fail=1; fi
}
mission_went_on() {  # the mission flew to its end: no failsafe changed the state
  logged "the mission flew to its end" 'transition MISSION -> HOLD: mission complete'
  not_logged "no failsafe transition" 'transition [A-Z]+ -> [A-Z]+: failsafe'
}
case "$kind" in
  ahrs_150ms)
    landing_checks; no_stop_in_air; mission_went_on
    check "the late ahrs.Solution counted ($(jq .ahrs_late_events $d) events)" "[ \"\$(jq .ahrs_late_events $d)\" -ge 1 ]"
    ;;
  ahrs_1s)
    landing_checks; no_stop_in_air
    logged "held on the late ahrs.Solution" "transition MISSION -> HOLD: failsafe: flight controller's ahrs.Solution late, holding position"
    not_logged "never landed by a failsafe" 'transition [A-Z]+ -> LAND: failsafe'
    logged "landed on the operator's command" 'transition HOLD -> LAND: land command'
    ;;
  ahrs_5s)
    landing_checks; no_stop_in_air
    logged "held on the late ahrs.Solution" "transition MISSION -> HOLD: failsafe: flight controller's ahrs.Solution late"
    logged "landed on the lost ahrs.Solution" "transition HOLD -> LAND: failsafe: flight controller's ahrs.Solution lost, landing"
    not_logged "the motors never stopped by lfcd" 'attitude controller offline, motors stopped'
    ;;
  flood_5s)
    # Far beyond a real bus (1 Mbit/s carries at most ~8000 frames/s): in the guest the flood
    # overflows every socket's receive queue, the flight controller's frames among them, and takes
    # the CPUs mocap arrives on, so the ahrs.Solution and mocap may go late for long enough to
    # HOLD or to level the vehicle. Whatever happens is graded, never a stop in the air; it lands.
    landing_checks; no_stop_in_air
    check "the flood counted and refused ($(jq -c .can $d))" "[ \$(jq '.can.rx_malformed + .can.rx_foreign' $d) -gt 1000 ]"
    not_logged "lfcd never stopped the motors in flight" 'attitude controller offline|ESC offline or failed, motors stopped'
    not_logged "no deadline-miss landing" 'failsafe: repeated deadline misses'
    ;;
  link_recreate)
    # Deleting a netdev in the emulated guest holds the kernel's RTNL lock for hundreds of ms:
    # lfc-sim's rebind (bind takes RTNL) and with it its mocap stalled 500 ms in one CI run, and
    # lfcd landed blind as its policy says. The row asserts what must hold either way.
    landing_checks; no_stop_in_air
    check "lfcd saw the interface go and come back ($(jq .can.link_events $d) link events)" "[ \"\$(jq .can.link_events $d)\" -ge 1 ]"
    check "lfc-sim rebound its socket" "grep -q 'CAN vcan0 reopened' $out/sim.log"
    not_logged "lfcd never stopped the motors in flight" 'attitude controller offline|ESC offline or failed, motors stopped'
    ;;
  link_200ms|mocap_50hz|mocap_jitter|cpu_hog_300ms)
    landing_checks; no_stop_in_air; mission_went_on
    ;;
  link_3s)
    landing_checks; no_stop_in_air
    logged "held on the late ahrs.Solution" "transition MISSION -> HOLD: failsafe: flight controller's ahrs.Solution late"
    # ESC status is the first stream to time out (esc_status_timeout_ms 1200 < ahrs_land_ms 1500).
    logged "then landed by a failsafe (the ESCs or the ahrs stream lost)" \
      "transition HOLD -> LAND: failsafe: (ESC offline or failed|flight controller's ahrs.Solution lost), landing"
    not_logged "the motors never stopped by lfcd" 'attitude controller offline, motors stopped'
    check "the flight controller flew on by itself meanwhile" "grep -q \"motors driven by the FC's failsafe descent\" $out/sim.log"
    ;;
  ahrs_150ms_motors|ahrs_1s_motors|ahrs_5s_motors)
    landing_checks; no_stop_in_air
    cycles=$(jq .can.mocap_attitude_cycles $d) least=100
    [ "$kind" = ahrs_150ms_motors ] && least=5  # 150 ms paused, stale from 100 ms: ~50 ms at 400 Hz
    check "the attitude loop flew on the mocap orientation ($cycles cycles >= $least)" "[ \"$cycles\" -ge $least ]"
    not_logged "the motors never stopped by lfcd" 'attitude controller offline, motors stopped'
    case "$kind" in
      ahrs_150ms_motors)
        mission_went_on
        check "the late ahrs.Solution counted ($(jq .ahrs_late_events $d) events)" "[ \"\$(jq .ahrs_late_events $d)\" -ge 1 ]"
        ;;
      ahrs_1s_motors)
        logged "held on the late ahrs.Solution" 'transition MISSION -> HOLD: failsafe: ahrs.Solution late, holding position on the mocap orientation'
        not_logged "never landed by a failsafe" 'transition [A-Z]+ -> LAND: failsafe'
        logged "landed on the operator's command" 'transition HOLD -> LAND: land command'
        ;;
      ahrs_5s_motors)
        logged "held on the late ahrs.Solution" 'transition MISSION -> HOLD: failsafe: ahrs.Solution late, holding position on the mocap orientation'
        logged "landed on the mocap orientation" 'transition HOLD -> LAND: failsafe: ahrs.Solution lost, landing on the mocap orientation'
        ;;
    esac
    ;;
  esc_error_motors)
    landing_checks; no_stop_in_air
    logged "landed on the unhealthy ESC" 'transition MISSION -> LAND: failsafe: ESC offline or failed, landing'
    check "the attitude loop never left the ahrs.Solution ($(jq .can.mocap_attitude_cycles $d) mocap cycles)" \
      "[ \"\$(jq .can.mocap_attitude_cycles $d)\" = 0 ]"
    ;;
  fc_silent)
    logged "held, then landed, on the lost ahrs.Solution" "transition HOLD -> LAND: failsafe: flight controller's ahrs.Solution lost, landing"
    logged "motors stopped once the FC was silent on both streams" 'transition LAND -> DISARMED: failsafe: attitude controller offline, motors stopped'
    check "daemon ended DISARMED" "[ \"\$(jq -r .final_state $d)\" = DISARMED ]"
    ;;
  mocap_150ms)
    landing_checks; no_stop_in_air
    logged "level descent while mocap was stale" 'MISSION: failsafe: mocap stale'
    logged "mocap recovered" 'MISSION: mocap recovered'
    logged "the mission flew to its end" 'transition MISSION -> HOLD: mission complete'
    ;;
  geofence_push)
    landing_checks; no_stop_in_air
    logged "held at the fence" 'transition MISSION -> HOLD: failsafe: geofence breached, holding at the fence'
    logged "then landed" 'transition HOLD -> LAND: failsafe: geofence hold elapsed, landing'
    # The vehicle crossed y = -3 m (lfc-sim's truth, column 3) and came back to the fence point.
    min_y=$(awk -F, 'NR > 1 && $16 == 0 && ($3 < m || m == "") {m = $3} END {print (m == "" ? 99 : m)}' "$out/sim_trajectory.csv")
    check "pushed across the fence (min airborne y $min_y m < -3.0)" "lt $min_y -3.0"
    ;;
  kill_takeoff|kill_land)
    from=TAKEOFF; [ "$kind" = kill_land ] && from=LAND
    logged "killed in $from" "transition $from -> KILLED: kill command"
    stopped_in_air
    check "daemon ended KILLED" "[ \"\$(jq -r .final_state $d)\" = KILLED ]"
    ;;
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
    [[ ${LFC_SIL_CAN:-vcan0} == mcast:* ]] ||  # cangen's noise: SocketCAN only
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
    run_s=$(jq -s --argjson t "$t_last" '[range(0; 4) as $i | [.[] | select(.type == "uavcan.equipment.esc.Status" and .esc_index == $i
             and .t > $t + 0.5)] | first | .power_rating_pct] | min' <<< "$json")
    echo "lfcd's last frame at $t_last; the lowest ESC power 0.5 s later: ${run_s}%"
    check "the daemon was gone from the bus" "[ \"\$(jq -s --argjson t $t_last '[.[] | select(.src == 100 and .t > \$t)] | length' <<< \"\$json\")\" = 0 ]"
    check "the flight controller flew on without lfcd (every ESC above 0 % 0.5 s later: ${run_s}%)" "[ \"$run_s\" != null ] && [ \"$run_s\" -gt 0 ]"
    check "then descended by itself" "grep -q \"motors driven by the FC's failsafe descent\" $out/sim.log"
    check "landed, motors stopped" "[ \"\$(jq .landed $s)\" = true ] && [ \"\$(jq .motors_stopped $s)\" = true ]"
    check "touchdown $(jq .last_touchdown_speed_mps $s) m/s < 0.5" "lt \$(jq .last_touchdown_speed_mps $s) 0.5"
    no_stop_in_air
    ;;
esac
[ $fail = 0 ] || { tail -30 "$out/commands.log"; tail -30 "$out/lfcd.log"; }
exit $fail
