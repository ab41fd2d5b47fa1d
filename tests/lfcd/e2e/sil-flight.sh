#!/usr/bin/env bash
# tests/lfcd/e2e/sil-flight.sh BIN_DIR OUT_DIR [SCENARIO...]: one software-in-the-loop flight,
# lfc-sim and lfcd as two processes over DDS and vcan0. Run it where vcan0 exists (inside
# scripts/vcan-run). Used by scripts/demo and by the vcan end-to-end tests.
#
# Environment: LFC_SIL_SCENARIO (config/sim-scenarios name flown by both processes, default
# experiment_arc), LFC_SIL_MISSION_S (mission duration, default the scenario's), LFC_SIL_FAULT ("" or a
# lfc-sim stdin fault command sent mid-mission), LFC_SIL_FAULT_AT_S (seconds into the mission, 10),
# LFC_SIL_KILL=1 (kill instead of landing), LFC_SIL_RECORD=1 (MCAP recording with lfc-topic).
# Writes OUT_DIR/{lfcd.log, sim.log, lfcd_stats.json, sim_summary.json, trajectory.csv,
# sim_trajectory.csv, commands.log, flight.mcap}. Exit 0 when the sequence ran (the callers judge
# the figures), 1 when a process died or a command was refused.
set -uo pipefail
bin=$1 out=$2
root=$(cd "$(dirname "$0")/../../.." && pwd)
mkdir -p "$out"
cd "$root"
scenario=${LFC_SIL_SCENARIO:-experiment_arc}
# Guest settings: every system call costs 150-250 us in the one-CPU user-mode-Linux guest, whose
# CPU is shared with the host's other work (a loaded host left the guest ~20 Hz of mocap), so:
# ahrs.Solution at 25 Hz instead of 200, telemetry at 2 Hz, the CAN keep-alive at 50 ms, the
# arming check accepts a mocap rate down to LFC_SIL_MIN_RATE_HZ (20), the mocap reader samples up
# to 300 ms old, ahrs.Solution up to 1500 ms old (the simulator itself stalls for up to 0.5 s there), and the mocap failsafes trip at LFC_SIL_STALE_MS / LFC_SIL_LOST_MS (250 / 1500 ms:
# starting a command tool stalls mocap delivery for 100-200 ms there). Everything else is the
# shipped configuration. The deadline-miss failsafe is raised to LFC_SIL_MISS_LIMIT (200) per second:
# the guest misses 8 ms deadlines whenever the host is busy (the misses are still counted).
# LFC_SIL_RT_PRIORITY=N overrides the four threads' SCHED_FIFO priorities (0 = SCHED_OTHER: on an
# overloaded one-CPU guest FIFO threads starve the simulator that feeds them).
sed -e "s#^stats_file: \"\"#stats_file: \"$out/lfcd_stats.json\"#" \
    -e "s#^  trajectory_file: \"\" #  trajectory_file: \"$out/trajectory.csv\" #" \
    -e "s#^  mocap_min_rate_hz: 80 #  mocap_min_rate_hz: ${LFC_SIL_MIN_RATE_HZ:-20} #" \
    -e "s#^  rate_hz: 10  #  rate_hz: 2   #" \
    -e "/name: lfc-can/,/event_timeout_us/s#event_timeout_us: 20000#event_timeout_us: 50000#" \
    -e "s#^    max_age_ms: 100 #    max_age_ms: 300 #" \
    -e "s#^  deadline_miss_limit: 5 #  deadline_miss_limit: ${LFC_SIL_MISS_LIMIT:-200} #" \
    -e "s#^  ahrs_timeout_ms: 100 #  ahrs_timeout_ms: ${LFC_SIL_AHRS_TIMEOUT_MS:-1500} #" \
    -e "s#^  mocap_stale_ms: 100 #  mocap_stale_ms: ${LFC_SIL_STALE_MS:-250} #" \
    -e "s#^  mocap_lost_ms: 500 #  mocap_lost_ms: ${LFC_SIL_LOST_MS:-1500} #" \
    -e "s@^mission: experiment_arc\$@mission: $scenario@" \
    ${LFC_SIL_MISSION_S:+-e "s@^mission: $scenario\$@mission: $scenario\nmission_duration_s: $LFC_SIL_MISSION_S@"} \
    config/lfcd.yaml > "$out/lfcd.yaml"
if [ -n "${LFC_SIL_RT_PRIORITY:-}" ]; then
  sed -i -E "s/^    priority: [0-9]+/    priority: $LFC_SIL_RT_PRIORITY/" "$out/lfcd.yaml"
fi
sed -e 's#ahrs_rate_hz: 200 #ahrs_rate_hz: 25 #' -e "s#^scenario: experiment_arc\$#scenario: $scenario#" config/sim.yaml > "$out/sim.yaml"

log() { echo "[$(date +%T)] $*" | tee -a "$out/commands.log" >&2; }
topic() { "$bin/lfc-topic" "$@"; }
rm -f "$out/sim.in" "$out/cmd.in"; mkfifo "$out/sim.in" "$out/cmd.in"
exec 3<>"$out/sim.in"
# One command session for the whole flight, started first: creating a DDS participant is the slow
# part in the guest (10-15 s of its one CPU), so one per command stalled the simulator mid-flight.
# Its stdin is the read end of cmd.in; this script holds the only write end (fd 4, which no other
# child inherits), so closing fd 4 ends the session.
topic --config "$out/lfcd.yaml" command rt/lfc/command --ack-timeout 10 --timeout 30 < "$out/cmd.in" 3>&- > "$out/commands.out" 2>&1 &
ctl=$!
exec 4> "$out/cmd.in"
for _ in $(seq 1 120); do grep -q '^ready' "$out/commands.out" && break; sleep 0.5; done
"$bin/lfc-sim" --config "$out/sim.yaml" --out "$out" <&3 4>&- > "$out/sim.log" 2>&1 &
sim=$!
rec=""
if [ "${LFC_SIL_RECORD:-0}" = 1 ]; then
  # Started before the daemon so its discovery burst is over before arming; a few topics only.
  topic --config "$out/lfcd.yaml" record --out "$out/flight.mcap" rt/vrpn_mocap/lfc1/pose \
    rt/lfc/reference rt/lfc/mode rt/lfc/obstacles 3>&- 4>&- > "$out/record.log" 2>&1 &
  rec=$!
  sleep 4
fi
sleep 2
"$bin/lfcd" --config "$out/lfcd.yaml" 3>&- 4>&- > "$out/lfcd.log" 2>&1 &
daemon=$!
status=0
request=100
send() {  # send KIND [OPTIONS]: one command through the session; 0 when its ack says accepted
  request=$((request + 1))
  echo "$* --request-id $request" >&4
  local deadline=$(( $(date +%s) + 60 ))
  while [ "$(date +%s)" -lt "$deadline" ]; do
    if grep -qE "^ack request_id $request: " "$out/commands.out"; then
      grep -qE "^ack request_id $request: accepted" "$out/commands.out"; return
    fi
    grep -q "^error: line $((request - 100)):" "$out/commands.out" && return 1
    sleep 0.2
  done
  return 1
}
cmd() {  # cmd KIND: sends one command, logs the outcome
  if send "$@"; then log "$1 accepted"; else log "$1 REFUSED"; status=1; fi
}
mode_is() {  # mode_is REGEX TIMEOUT_S: waits until lfcd logs a transition matching REGEX
  local deadline=$(( $(date +%s) + $2 ))
  while [ "$(date +%s)" -lt "$deadline" ]; do
    grep -qE "transition $1" "$out/lfcd.log" && return 0
    kill -0 $daemon 2>/dev/null || return 1
    sleep 0.5
  done
  return 1
}
sleep 6
for attempt in 1 2 3 4 5; do  # the first seconds after start-up: mocap rate and CAN nodes settle
  if send arm; then
    log "arm accepted"
    if send takeoff; then
      log "takeoff accepted"; break
    fi
    log "takeoff refused (attempt $attempt)"
  else
    log "arm refused (attempt $attempt), retrying"
  fi
  sleep 3
  [ $attempt = 5 ] && status=1
done
mode_is "TAKEOFF -> HOLD" 40 && log "takeoff complete: HOLD" || { log "no HOLD after takeoff"; status=1; }
sleep 3
cmd start_trajectory
if [ -n "${LFC_SIL_FAULT:-}" ]; then
  sleep "${LFC_SIL_FAULT_AT_S:-10}"
  log "fault: $LFC_SIL_FAULT"; echo "$LFC_SIL_FAULT" >&3
fi
if [ "${LFC_SIL_KILL:-0}" = 1 ]; then
  sleep 5
  cmd kill
  sleep 2
else
  mission_s=$(awk '/^duration_s:/ {print $2}' config/sim-scenarios/$scenario.yaml)
  # The mission ends in HOLD (then we land), or a failsafe lands the vehicle by itself.
  mode_is "(MISSION -> HOLD|-> LAND|-> DISARMED)" $(( ${LFC_SIL_MISSION_S:-$mission_s} + 60 )) || { log "mission never ended"; status=1; }
  grep -qE "transition (MISSION|HOLD) -> HOLD|MISSION -> HOLD" "$out/lfcd.log" && ! grep -qE "transition [A-Z]* -> (LAND|DISARMED)" "$out/lfcd.log" && cmd land
  mode_is "[A-Z]* -> DISARMED" 60 && log "landed: DISARMED" || { log "never DISARMED"; status=1; }
fi
sleep 1
[ -n "$rec" ] && { kill -INT $rec 2>/dev/null; wait $rec; }
kill -TERM $daemon; wait $daemon; drc=$?
log "lfcd exit status $drc"; [ $drc = 0 ] || status=1
kill -TERM $sim; wait $sim
exec 4>&-; wait $ctl
cat "$out/commands.out" >> "$out/commands.log"
exec 3>&-
exit $status
