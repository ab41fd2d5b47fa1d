#!/usr/bin/env bash
# tests/lfcd/e2e/sil-flight.sh BIN_DIR OUT_DIR: one software-in-the-loop flight, lfc-sim and lfcd
# as two processes over DDS and vcan0, commanded through one `lfc-topic command` session. Run it
# where vcan0 exists (inside scripts/vcan-run). Used by scripts/demo and the vcan end-to-end tests
# (check_flight.sh judges the figures).
#
# Environment:
#   LFC_SIL_SCENARIO    config/sim-scenarios name flown by both processes (experiment_arc)
#   LFC_SIL_MISSION_S   mission duration (default the scenario's)
#   LFC_SIL_MOCAP_HZ    mocap rate, and with it the daemon's loop periods (default 100, as shipped)
#   LFC_SIL_FAULT       a lfc-sim stdin fault command sent LFC_SIL_FAULT_AT_S (10) s into the mission
#   LFC_SIL_HOST_FAULT  at the same time, a fault of the machine lfcd runs on (in the background):
#                       link_down S (ip link set vcan0 down, S s later up) | link_recreate (vcan0
#                       deleted and added again) | flood S (cangen -g 0 -e -i: random extended
#                       frames as fast as the bus takes them, for S s) | cpu_hog MS (a busy loop at
#                       SCHED_FIFO LFC_SIL_HOG_PRIORITY (26, lfcd's highest) on CPU 0 for MS ms)
#   LFC_SIL_END         land (the mission, then land) | kill (a kill command LFC_SIL_END_AT_S (5) s
#                       into the mission) | kill_takeoff (kill 0.5 s after takeoff is accepted) |
#                       kill_land (kill 1 s into the landing after the mission) | kill_daemon (SIGKILL to lfcd in HOLD,
#                       then wait until lfc-sim's flight controller has landed by itself) | sim_restart
#                       (SIGKILL to lfc-sim before arming, restarted 'til lfcd reports it back;
#                       then take off, hold, land)
#   LFC_SIL_NOISE=1     during the mission: random extended frames from cangen on vcan0, a burst of
#                       NaN mocap and a mocap jump, and out-of-range / not-allowed commands
#   LFC_SIL_AFTER_S     seconds to wait once the mission ended (or a failsafe held) before the script
#                       lands the vehicle itself (default 0): lets a failsafe's later steps happen
#   LFC_SIL_BUS_LOG=1   candump -L vcan0 into OUT_DIR/bus.log for the whole flight
#   LFC_SIL_RECORD=1    MCAP recording of a few topics with lfc-topic
#   LFC_SIL_OUTPUT_MODE attitude (default, as shipped) | motors: lfcd's output_mode motors, its CAN
#                       thread periodic at 400 Hz (period_us 2500, as config/lfcd.yaml says)
#   LFC_SIL_CAN         can.interface of both processes: vcan0 (default) or mcast:B, the DroneCAN
#                       UDP multicast bus (no kernel CAN needed; cangen noise and candump skipped)
#   LFC_SIL_OBSTACLES   as shipped (default: the ObstacleArray) | bodies: the scenario's obstacle 1
#                       reaches lfcd only as the mocap body LFC_SIL_BODY (dds.obstacles.bodies of
#                       both configs, lfcd's source: bodies, lfc-sim --obstacles bodies); the
#                       obstacles rest until the mission starts (obstacles_clock: command,
#                       `obstacles_start` when start_trajectory is accepted), and after the mission
#                       the body's poses stop (`bodies_off`) until lfcd logs the body dropped
#   LFC_SIL_OBSTACLES_CLOCK=command   the scenario's obstacles rest until the mission starts (as
#                       with bodies)
#   LFC_SIL_BODY        that body's flow mapping (default: id 1 on rt/vrpn_mocap/obstacle1/pose, the
#                       experiment's 0.35 m column, 2.4 m high, its 0.75 m zone and the default
#                       gains' field: a = 6 m/s in x and y, c = (0.75 - 0.35) / 2.25 m)
# Writes OUT_DIR/{lfcd.log, sim.log, lfcd_stats.json, sim_summary.json, trajectory.csv,
# sim_trajectory.csv, commands.log (this script's steps and the session's ack lines),
# events.env (wall-clock epoch seconds of the kill / daemon kill), bus.log, flight.mcap} and lfcd's
# onboard log, OUT_DIR/flight_logs/*.mcap.
# Exit 0 when the sequence ran, 1 when a process died or a command was refused.
#
# The shipped configuration flies as it is, natively and in the QEMU guest of scripts/vcan-run:
# config/lfcd.yaml and config/sim.yaml at 100 Hz mocap with every failsafe threshold as shipped.
# The only edits are where files go (stats, trajectory), the scenario and, when asked for,
# LFC_SIL_MOCAP_HZ (default 100, the shipped rate) with the loop periods scaled to it.
# Every file of the flight (logs, CSVs, FIFOs) lives on a tmpfs while it flies (LFC_SIL_WORK_DIR,
# default a fresh folder under /dev/shm) and is copied to OUT_DIR when it ends. The QEMU guest's
# root is the host's / over virtio-9p, where a FIFO cannot be made, and writing to it stalls the
# whole guest: cyclictest at SCHED_FIFO 80 in the guest, 30 s, while a shell appends 20000 lines
# of 80 bytes: max 72 ms to a file over 9p, 11-13 ms to /dev/shm (2026-12-15, rt kernel, idle
# host). The binaries the flight starts while flying (cangen) are read once beforehand.
# This script waits with bash builtins only (no grep/sleep/date processes in its polling loops):
# a process start costs the emulated guest tens of milliseconds of a CPU the flight needs.
set -uo pipefail
bin=$1 final_out=$2
root=$(cd "$(dirname "$0")/../../.." && pwd)
mkdir -p "$final_out" || exit 1
final_out=$(cd "$final_out" && pwd)
out=${LFC_SIL_WORK_DIR:-$(mktemp -d /dev/shm/lfc-sil.XXXXXX)} || { echo "sil-flight: no work folder on /dev/shm" >&2; exit 1; }
mkdir -p "$out"
fifos=$out
finish() {  # copies the flight's files (not its FIFOs) to OUT_DIR and removes the work folder
  local f
  for f in "$out"/*; do [ -f "$f" ] && cp "$f" "$final_out/"; done
  rm -rf "$final_out/flight_logs"  # this flight's onboard log only
  [ -d "$out/flight_logs" ] && cp -r "$out/flight_logs" "$final_out/"
  [ -z "${LFC_SIL_WORK_DIR:-}" ] && rm -rf "$out"
}
trap finish EXIT
# Stopped from outside (ctest's timeout, ^C): lfcd, lfc-sim and the tools go with it, so no
# vehicle keeps flying on the bus and the domain for the next flight to meet.
abort() {
  trap - TERM INT HUP
  local j
  for j in $(jobs -p); do kill -KILL "$j" 2>/dev/null; done
  exit 143
}
trap abort TERM INT HUP
cd "$root"
scenario=${LFC_SIL_SCENARIO:-experiment_arc}
end=${LFC_SIL_END:-land}
hz=${LFC_SIL_MOCAP_HZ:-100}
period_us=$((1000000 / hz))
# The onboard log in OUT_DIR/flight_logs, its windows wide enough to hold the whole run, so that
# it holds every sample lfcd published (check_flight.sh compares it with lfcd's counters).
lfcd_edits=(-e "s#^stats_file: \"\"#stats_file: \"$out/lfcd_stats.json\"#"
            -e "s#^  folder: /var/log/lfc #  folder: $out/flight_logs #"
            -e "s#^  pre_arm_s: 5 #  pre_arm_s: 600 #" -e "s#^  post_disarm_s: 5 #  post_disarm_s: 600 #"
            -e "s#^  trajectory_file: \"\" #  trajectory_file: \"$out/trajectory.csv\" #"
            -e "s#^    period_us: 10000\b#    period_us: $period_us#"
            -e "s#^    deadline_us: 8000\b#    deadline_us: $((period_us * 8 / 10))#"
            -e "s#^    event_timeout_us: 20000\b#    event_timeout_us: $((period_us * 2))#"
            -e "s#^    event_timeout_us: 30000\b#    event_timeout_us: $((period_us * 3))#"
            -e "s@^mission: experiment_arc\$@mission: $scenario@")
[ -n "${LFC_SIL_MISSION_S:-}" ] &&
  lfcd_edits+=(-e "s@^mission: $scenario\$@mission: $scenario\nmission_duration_s: $LFC_SIL_MISSION_S@")
sim_edits=(-e "s#^scenario: experiment_arc\$#scenario: $scenario#" -e "s#^  rate_hz: 100 #  rate_hz: $hz #"
           -e "s#^io_rate_hz: 100 #io_rate_hz: $hz #")
obstacles=${LFC_SIL_OBSTACLES:-}
sim_args=()
if [ "$obstacles" = bodies ]; then
  body=${LFC_SIL_BODY:-"{topic: rt/vrpn_mocap/obstacle1/pose, id: 1, shape: cylinder, radius_m: 0.35, height_m: 2.4, detection_radius_m: 0.75, zone_gain_mps: [6, 6, 0], zone_extent_m: [0.1778, 0.1778, 0.1778]}"}
  lfcd_edits+=(-e "s@^    source: both @    source: bodies @" -e "s@^    bodies: \[\] @    bodies: [$body] @")
  sim_edits+=(-e "s@^    bodies: \[\] @    bodies: [$body] @" -e "s@^obstacles_clock: start @obstacles_clock: command @")
  sim_args=(--obstacles bodies)
fi
obstacles_clock=${LFC_SIL_OBSTACLES_CLOCK:-}
[ "$obstacles" = bodies ] && obstacles_clock=command
[ "$obstacles_clock" = command ] && [ "$obstacles" != bodies ] && sim_edits+=(-e "s@^obstacles_clock: start @obstacles_clock: command @")
can=${LFC_SIL_CAN:-vcan0}  # the bus of both processes; the vcan-only tools need a SocketCAN one
socketcan=1; [[ $can == mcast:* ]] && socketcan=0
lfcd_edits+=(-e "s#^  interface: vcan0 #  interface: $can #")
sim_edits+=(-e "s#^  interface: vcan0 #  interface: $can #")
if [ "${LFC_SIL_OUTPUT_MODE:-attitude}" = motors ]; then  # lfcd's own attitude loop, as the file says
  lfcd_edits+=(-e "s#^output_mode: attitude\$#output_mode: motors#"
               -e "/^  can_interface:/,/^\$/{s#^    mode: event #    mode: periodic #;s#^    period_us: [0-9]*#    period_us: 2500#;s#^    deadline_us: [0-9]*#    deadline_us: 2000#}")
fi
sed "${lfcd_edits[@]}" config/lfcd.yaml > "$out/lfcd.yaml"
sed "${sim_edits[@]}" config/sim.yaml > "$out/sim.yaml"
if [ -n "${LFC_SIL_RT_PRIORITY:-}" ]; then
  sed -i -E "s/^    priority: [0-9]+/    priority: $LFC_SIL_RT_PRIORITY/" "$out/lfcd.yaml"
fi
mission_s=${LFC_SIL_MISSION_S:-}
if [ -z "$mission_s" ]; then
  while read -r key value _; do [ "$key" = duration_s: ] && mission_s=$value; done < "config/sim-scenarios/$scenario.yaml"
fi

# --- builtin-only helpers ---------------------------------------------------------------------
rm -f "$fifos/sim.in" "$fifos/cmd.in" "$fifos/nap"
mkfifo "$fifos/sim.in" "$fifos/cmd.in" "$fifos/nap" || { echo "sil-flight: cannot make FIFOs in $fifos" >&2; exit 1; }
exec 5<>"$fifos/nap"  # never written: `read -t` on it is a sleep without a process
nap() { [[ $1 == -* || $1 == 0 ]] || read -r -t "$1" -u 5 _; true; }
log() { printf '[%(%T)T] %s\n' -1 "$*" >> "$out/commands.log"; printf '[%(%T)T] %s\n' -1 "$*" >&2; }
has() {  # has FILE REGEX [SKIP]: a line of FILE after its first SKIP lines matches REGEX
  local line n=0 skip=${3:-0}
  while IFS= read -r line; do n=$((n + 1)); [ $n -gt "$skip" ] && [[ $line =~ $2 ]] && return 0; done < "$1"
  return 1
}
lines_in() {  # lines_in FILE: its number of lines
  local line n=0
  while IFS= read -r line; do n=$((n + 1)); done < "$1"
  printf '%s' $n
}
line_of() {  # line_of FILE REGEX: the last matching line
  local line found=""
  while IFS= read -r line; do [[ $line =~ $2 ]] && found=$line; done < "$1"
  printf '%s' "$found"
}
count_of() {  # count_of FILE REGEX: how many lines of FILE match REGEX
  local line n=0
  while IFS= read -r line; do [[ $line =~ $2 ]] && n=$((n + 1)); done < "$1"
  printf '%s' $n
}
epoch() { printf '%s' "$EPOCHREALTIME"; }
if ! { has "$out/lfcd.yaml" "^  interface: $can " && has "$out/sim.yaml" "^  interface: $can "; }; then
  echo "sil-flight: LFC_SIL_CAN=$can: config/lfcd.yaml or config/sim.yaml lost the interface line it edits" >&2; exit 1
fi
if [ "$obstacles" = bodies ] && ! { has "$out/lfcd.yaml" '^    source: bodies' && has "$out/lfcd.yaml" "^    bodies: \[\{" &&
                                     has "$out/sim.yaml" "^    bodies: \[\{" && has "$out/sim.yaml" '^obstacles_clock: command'; }; then
  echo "sil-flight: LFC_SIL_OBSTACLES=bodies: config/lfcd.yaml or config/sim.yaml lost the lines it edits" >&2; exit 1
fi

# --- processes ---------------------------------------------------------------------------------
# Read what starts mid-flight once now, so that its start does not go to the 9p root then.
for b in cangen candump ip chrt taskset timeout; do p=$(command -v $b) && cat "$p" > /dev/null; done
exec 3<>"$fifos/sim.in"
# One command session for the whole flight, started first: creating a DDS participant is the slow
# part (seconds of a CPU in the emulated guest), so one per command would stall the flight.
# Its stdin is the read end of cmd.in; this script holds the only write end (fd 4, which no other
# child inherits), so closing fd 4 ends the session.
"$bin/lfc-topic" --config "$out/lfcd.yaml" command rt/lfc/command --ack-timeout 10 --timeout 30 \
  < "$fifos/cmd.in" 3>&- 5>&- > "$out/commands.out" 2>&1 &
ctl=$!
exec 4> "$fifos/cmd.in"
for _ in $(seq 1 240); do has "$out/commands.out" '^ready' && break; nap 0.5; done
bus_log=""
if [ "${LFC_SIL_BUS_LOG:-0}" = 1 ] && [ $socketcan = 1 ]; then
  candump -L vcan0 3>&- 4>&- 5>&- > "$out/bus.log" 2>&1 &
  bus_log=$!
fi
# The simulator is the vehicle: on a real one the physics and the flight controller never wait
# for the companion computer, which here shares its CPUs. So it runs above lfcd's SCHED_FIFO
# threads (LFC_SIL_SIM_PRIORITY, default 40; 0 = SCHED_OTHER): a busy lfcd must not starve the
# vehicle and the mocap it flies on.
sim_prio=${LFC_SIL_SIM_PRIORITY:-40}
sim_sched=(chrt -f "$sim_prio")
[ "$sim_prio" = 0 ] && sim_sched=()
start_sim() {
  "${sim_sched[@]}" "$bin/lfc-sim" --config "$out/sim.yaml" --out "$out" "${sim_args[@]}" <&3 4>&- 5>&- >> "$out/sim.log" 2>&1 &
  sim=$!
}
start_sim
rec=""
if [ "${LFC_SIL_RECORD:-0}" = 1 ]; then
  # Started before the daemon so its discovery burst is over before arming; a few topics only.
  "$bin/lfc-topic" --config "$out/lfcd.yaml" record --out "$out/flight.mcap" rt/vrpn_mocap/lfc1/pose \
    rt/lfc/reference rt/lfc/mode rt/lfc/obstacles 3>&- 4>&- 5>&- > "$out/record.log" 2>&1 &
  rec=$!
  nap 4
fi
nap 2
: > "$out/lfcd.log"  # before the start: this script reads it at once
"$bin/lfcd" --config "$out/lfcd.yaml" 3>&- 4>&- 5>&- >> "$out/lfcd.log" 2>&1 &
daemon=$!
status=0

# --- commands ----------------------------------------------------------------------------------
request=100
send() {  # send KIND [OPTIONS]: one command through the session; 0 when its ack says accepted
  request=$((request + 1))
  echo "$* --request-id $request" >&4
  local until=$((SECONDS + 60))
  while [ $SECONDS -lt $until ]; do
    if has "$out/commands.out" "^ack request_id $request: "; then
      has "$out/commands.out" "^ack request_id $request: accepted"; return
    fi
    has "$out/commands.out" "^error: line $((request - 100)):" && return 1
    nap 0.3
  done
  return 1
}
ack_of() { line_of "$out/commands.out" "^(ack request_id $request|error: line $((request - 100))):"; }
cmd() {  # cmd KIND [OPTIONS]: a command that must be accepted
  if send "$@"; then log "$1 accepted"; else log "$1 REFUSED ($(ack_of))"; status=1; fi
}
refused() {  # refused KIND [OPTIONS]: a command that must be rejected (its reason is logged)
  if send "$@"; then log "$* ACCEPTED, expected a rejection"; status=1; else log "$* rejected as expected ($(ack_of))"; fi
}
# lfcd.log's lines before the takeoff was accepted: the flight's transitions come after them. An
# arm undone on the ground ("ARMED -> DISARMED", retried) must not pass for the flight's end.
flight_from=0
mode_is() {  # mode_is REGEX TIMEOUT_S: waits until lfcd logs a transition matching REGEX (after flight_from)
  local until=$((SECONDS + $2))
  while [ $SECONDS -lt $until ]; do
    has "$out/lfcd.log" "transition $1" "$flight_from" && return 0
    kill -0 $daemon 2>/dev/null || return 1
    nap 0.5
  done
  return 1
}

wait_log() {  # wait_log REGEX TIMEOUT_S: waits until lfcd logs a line matching REGEX
  local until=$((SECONDS + $2))
  while [ $SECONDS -lt $until ]; do has "$out/lfcd.log" "$1" && return 0; nap 0.5; done
  return 1
}

host_fault() {  # host_fault KIND [ARG]: see LFC_SIL_HOST_FAULT; runs in the background
  local kind=$1 arg=${2:-}
  log "host fault: $*"
  case "$kind" in
    link_down)  # through the ip process started beforehand: a process start in the guest takes
                # longer than the gap (a 200 ms gap was 400 ms with one `ip` per step)
      ( echo "link set vcan0 down" >&6; log "vcan0 down"; nap "$arg"; echo "link set vcan0 up" >&6; log "vcan0 up" ) 3>&- 4>&- &
      ;;
    link_recreate)
      printf 'link delete vcan0\nlink add dev vcan0 type vcan\nlink set vcan0 up\n' >&6
      log "vcan0 deleted, added and set up"
      ;;
    flood)
      timeout "$arg" cangen vcan0 -g 0 -e -i 3>&- 4>&- 5>&- > /dev/null 2>&1 &
      ;;
    cpu_hog)
      # The loop ends itself by the clock (vDSO, no timer). On PREEMPT_RT the timer of `timeout`
      # expires in CPU 0's ktimers thread (SCHED_FIFO 1), which this loop starves: in the guest a
      # hog stopped by `timeout` alone never stopped, and CPU 0 was lost for good. `timeout` stays
      # as the backstop of a kernel without that trap.
      timeout 10 chrt -f "${LFC_SIL_HOG_PRIORITY:-26}" taskset -c 0 bash -c \
        'end=$(( ${EPOCHREALTIME/./} + $0 * 1000 )); while (( ${EPOCHREALTIME/./} < end )); do :; done' "$arg" 3>&- 4>&- 5>&- &
      ;;
    *) log "unknown host fault $kind"; status=1 ;;
  esac
}

if [[ ${LFC_SIL_HOST_FAULT:-} == link_* ]]; then  # one ip process, fed its commands when due
  # A FIFO, not a process substitution: the guest has no /dev/fd.
  rm -f "$fifos/ip.in"; mkfifo "$fifos/ip.in" || { echo "sil-flight: cannot make $fifos/ip.in" >&2; exit 1; }
  ip -force -batch - < "$fifos/ip.in" 3>&- 4>&- 5>&- >> "$out/ip.log" 2>&1 &
  exec 6> "$fifos/ip.in"
fi

# --- the flight --------------------------------------------------------------------------------
# Until lfcd reports its links up (mocap, the flight controller, the ESCs), then a second for the
# mocap rate's window: arming needs all of them.
wait_log "mocap (receiving|back)" 60 && wait_log "CAN: flight controller online" 30 && wait_log "CAN: ESCs online" 30 ||
  log "lfcd did not report every link up ($(line_of "$out/lfcd.log" "mocap|CAN: "))"
nap 1
if [ "$end" = sim_restart ]; then
  # The vehicle side disappears on the ground and comes back: lfcd stays up, reports both, refuses
  # to arm meanwhile, and flies once it is back.
  wait_log "mocap receiving" 60 && wait_log "CAN: flight controller online" 30 || { log "links never came up"; status=1; }
  echo "sim_killed_s=$(epoch)" >> "$out/events.env"
  kill -KILL $sim; wait $sim 2>/dev/null
  log "lfc-sim killed (SIGKILL)"
  wait_log "mocap lost" 30 && log "lfcd reported: $(line_of "$out/lfcd.log" "mocap lost")" || { log "mocap loss not reported"; status=1; }
  wait_log "CAN: flight controller offline" 30 && log "lfcd reported: $(line_of "$out/lfcd.log" "flight controller offline")" ||
    { log "FC loss not reported"; status=1; }
  refused arm
  kill -0 $daemon 2>/dev/null && log "lfcd still running" || { log "lfcd died"; status=1; }
  start_sim
  log "lfc-sim restarted"
  wait_log "mocap back" 60 && log "lfcd reported: $(line_of "$out/lfcd.log" "mocap back")" || { log "mocap recovery not reported"; status=1; }
  wait_log "CAN: flight controller online.*" 30 || status=1
  nap 3
fi
# Arm and take off as an operator does: retry while lfcd refuses for a reason that settles (the
# mocap rate over its 1 s window, the CAN nodes), for up to 60 s. A guest on a loaded host once
# measured the mocap rate outside 80-120 Hz for 15 s after start-up (CI, 2026-12-21).
armed=0 airborne=0 attempt=0 until=$((SECONDS + 60))
while [ $airborne = 0 ] && [ $SECONDS -lt $until ]; do
  attempt=$((attempt + 1))
  if [ $armed = 0 ]; then
    if send arm; then log "arm accepted"; armed=1; else log "arm refused (attempt $attempt: $(ack_of))"; fi
  fi
  if [ $armed = 1 ]; then
    flight_from=$(lines_in "$out/lfcd.log")
    if send takeoff; then log "takeoff accepted"; airborne=1; break; fi
    log "takeoff refused (attempt $attempt: $(ack_of))"
    has "$out/lfcd.log" "transition ARMED -> DISARMED" && armed=0
  fi
  nap 2
done
[ $airborne = 1 ] || { log "no takeoff within 60 s ($attempt attempts)"; status=1; }
if [ "$end" = kill_takeoff ]; then
  nap 0.5
  echo "kill_sent_s=$(epoch)" >> "$out/events.env"
  cmd kill
  mode_is "TAKEOFF -> KILLED" 10 && log "killed in TAKEOFF" || { log "no TAKEOFF -> KILLED"; status=1; }
  nap 3
  end=done
fi
[ "$end" = done ] || { mode_is "TAKEOFF -> HOLD" 60 && log "takeoff complete: HOLD" || { log "no HOLD after takeoff"; status=1; }; }
nap 1.5  # the hover settles (takeoff is done within 5 cm of the height)
if [ "$end" = done ]; then
  :
elif [ "$end" = sim_restart ]; then
  cmd land
  mode_is "[A-Z]* -> DISARMED" 90 && log "landed: DISARMED" || { log "never DISARMED"; status=1; }
elif [ "$end" = kill_daemon ]; then
  nap 2
  echo "daemon_killed_s=$(epoch)" >> "$out/events.env"
  stops_before=$(count_of "$out/sim.log" "motors driven by none")
  kill -KILL $daemon
  log "lfcd killed (SIGKILL) in HOLD"
  # The flight controller flies on alone (the last setpoint, then its own descent) until it lands.
  until=$((SECONDS + 30))
  while [ $SECONDS -lt $until ] && [ "$(count_of "$out/sim.log" "motors driven by none")" = "$stops_before" ]; do nap 0.5; done
  log "lfc-sim: $(line_of "$out/sim.log" "motors driven by none")"
  nap 1
else
  cmd start_trajectory --trajectory "$scenario"
  mission_start=$SECONDS
  [ "$obstacles_clock" = command ] && { echo "obstacles_start" >&3; log "obstacles start moving"; }
  if [ "${LFC_SIL_NOISE:-0}" = 1 ]; then
    nap 3
    if [ $socketcan = 1 ]; then
      log "noise: random extended frames on vcan0 every 50 ms from now on"
      cangen vcan0 -e -g 50 3>&- 4>&- 5>&- > /dev/null 2>&1 &
      noise=$!
    fi
    log "noise: NaN mocap for 0.1 s"; echo "mocap_nan 0.1" >&3
    nap 2
    log "noise: mocap jumps 0.5 m for 0.1 s"; echo "mocap_jump 0.5 0.1" >&3
    nap 1
    refused takeoff --altitude 9
    refused 77
    refused start_trajectory --trajectory no_such_trajectory
    refused arm
  fi
  if [ -n "${LFC_SIL_FAULT:-}${LFC_SIL_HOST_FAULT:-}" ]; then
    nap $(( ${LFC_SIL_FAULT_AT_S:-10} - (SECONDS - mission_start) ))
    echo "fault_s=$(epoch)" >> "$out/events.env"
    [ -n "${LFC_SIL_FAULT:-}" ] && { log "fault: $LFC_SIL_FAULT"; echo "$LFC_SIL_FAULT" >&3; }
    [ -n "${LFC_SIL_HOST_FAULT:-}" ] && host_fault $LFC_SIL_HOST_FAULT
  fi
  if [ "$end" = kill_land ]; then
    mode_is "(MISSION -> HOLD|[A-Z]+ -> (LAND|DISARMED))" $((mission_s + 60)) || { log "mission never ended"; status=1; }
    cmd land
    nap 1
    echo "kill_sent_s=$(epoch)" >> "$out/events.env"
    cmd kill
    mode_is "LAND -> KILLED" 10 && log "killed in LAND" || { log "no LAND -> KILLED"; status=1; }
    nap 3
  elif [ "$end" = kill ]; then
    nap $(( ${LFC_SIL_END_AT_S:-5} - (SECONDS - mission_start) ))
    echo "kill_sent_s=$(epoch)" >> "$out/events.env"
    cmd kill
    nap 2
  else
    # The mission ends in HOLD (then we land), or a failsafe lands the vehicle by itself.
    mode_is "(MISSION -> HOLD|[A-Z]+ -> (LAND|DISARMED))" $((mission_s + 60)) || { log "mission never ended"; status=1; }
    nap "${LFC_SIL_AFTER_S:-0}"  # a failsafe's later steps (HOLD, then LAND) before deciding to land
    if has "$out/lfcd.log" "transition MISSION -> HOLD" && ! has "$out/lfcd.log" "transition [A-Z]* -> (LAND|DISARMED)" "$flight_from"; then
      if [ "$obstacles" = bodies ]; then  # the stale-body rule, in HOLD (no avoidance there)
        echo "bodies_off" >&3; log "obstacle bodies silent"
        wait_log "obstacles: body [0-9]+ .* dropped: no pose for" 10 && log "lfcd reported: $(line_of "$out/lfcd.log" "dropped: no pose")" ||
          { log "body drop not reported"; status=1; }
      fi
      cmd land
    fi
    mode_is "[A-Z]* -> DISARMED" 90 && log "landed: DISARMED" || { log "never DISARMED"; status=1; }
  fi
  [ -n "${noise:-}" ] && kill $noise 2>/dev/null
fi
nap 1
[ -n "$rec" ] && { kill -INT $rec 2>/dev/null; wait $rec; }
if [ "$end" != kill_daemon ]; then
  kill -TERM $daemon; wait $daemon; drc=$?
  log "lfcd exit status $drc"; [ $drc = 0 ] || status=1
fi
kill -TERM $sim; wait $sim
[ -n "$bus_log" ] && { kill -INT $bus_log; wait $bus_log; }
exec 4>&-; wait $ctl
cat "$out/commands.out" >> "$out/commands.log"
exec 3>&- 5>&- 6>&-
exit $status
