# lfcd: the companion-computer flight daemon. Every key, its unit and its default.
# Units are in the key names: _ms milliseconds, _us microseconds, _s seconds, _hz hertz,
# _m metres, _mps metres per second. Unknown keys are errors; a bad value stops lfcd at start
# with "file:line: key: reason" and exit status 2.

# What the CAN interface sends:
#   attitude: lfc.AttitudeSetpoint (DSDL 20000) to the flight controller's onboard attitude
#             loop, as in the paper (position loop here, attitude loop on the vehicle);
#   motors:   lfcd runs the attitude loop itself from ahrs.Solution and sends esc.RawCommand
#             (on the mocap orientation while ahrs.Solution is stale, and lands).
output_mode: attitude

# The mission flown in MISSION: a scenario file (config/sim-scenarios/<name>.yaml or a path).
# From it: the reference trajectory (the virtual leader), duration_s (then HOLD), the vehicle
# (config/vehicles) and the gains (config/gains: position, attitude and lfc sections).
mission: experiment_arc
# mission_duration_s: 60  # optional: s, overrides the scenario's duration_s
# vehicle: quad_249g      # optional: overrides the mission's vehicle
# gains: default          # optional: overrides the mission's gains

# The four real-time threads (lfc::rt ThreadConfig): name (<= 15 chars), priority (0 =
# SCHED_OTHER, 1..99 SCHED_FIFO), cpus ([] = any), mode (event: woken by the previous stage;
# periodic), period_us (the expected input period / release period), deadline_us (cycle end
# after wake-up; default = period), event_timeout_us (run anyway after this long without input;
# default 2 x period), miss_fault_after / miss_clear_after (consecutive misses raising / clearing
# the deadline fault), stack_kib, prefault_kib, lock_memory.
# The chain is event-driven: a mocap sample wakes mocap_input, which wakes the reference
# generator, which wakes the position loop, which wakes the CAN interface. Priorities fall
# along the chain: on one CPU each stage finishes its cycle before the next one runs (the
# mocap-to-CAN latency is the sum of the stages either way), so each deadline measures its own
# stage; with one CPU per thread (cpus: [n]) the order does not matter. Modest SCHED_FIFO
# priorities (below the kernel's threaded IRQs at 50) leave the machine usable.
# Deadlines are 8 ms of the 10 ms period, sized so that the emulated QEMU test guest
# (docs/architecture.md, "The test guest") flies at these settings; on a companion computer
# 2000 us is ample.
threads:
  # The CPUs of every other thread (the DDS library's receive and event threads, the logger,
  # telemetry, commands, the supervisor); [] = any. On a 2-core companion computer, measured
  # (docs/runtime.md, "Placement"): the four RT threads' cpus: [1] and others_cpus: [0] halve the
  # chain's latency (DDS receive -> CAN write p50 155 -> 74 us) and cut lfcd's CPU time by a quarter.
  others_cpus: []
  mocap_input:
    name: lfc-mocap
    priority: 26
    cpus: []
    mode: event
    period_us: 10000          # mocap at 100 Hz
    deadline_us: 8000         # DDS wake-up to hand-over
    event_timeout_us: 20000   # the WaitSet timeout
  reference_generator:
    name: lfc-ref
    priority: 24
    cpus: []
    mode: event
    period_us: 10000
    deadline_us: 8000
    event_timeout_us: 20000   # without mocap the state machine still runs at 50 Hz (failsafes)
  position_loop:
    name: lfc-pos
    priority: 22
    cpus: []
    mode: event
    period_us: 10000
    deadline_us: 8000
    event_timeout_us: 30000
  can_interface:
    name: lfc-can
    priority: 20
    cpus: []
    mode: event               # attitude mode: event; motors mode: periodic, period_us <= 2500
    period_us: 10000
    deadline_us: 8000
    event_timeout_us: 20000   # keeps setpoints flowing (FC timeout 200 ms) when nothing new comes

# The flight state machine and failsafes (defaults from docs field numbers).
flight:
  mocap_stale_ms: 100         # older: attitude level, descend on the hover-thrust estimate
  mocap_lost_ms: 500          # older: blind controlled descent to landing (ArduPilot ext-nav 500 ms)
  mocap_min_rate_hz: 80       # arming needs the mocap rate in [min, max] (Crazyswarm2 80-120 Hz)
  mocap_max_rate_hz: 120
  takeoff_height_m: 1.2       # above the ground point captured at takeoff (the paper's 1.2 m)
  takeoff_tolerance_m: 0.05   # TAKEOFF -> HOLD within this of the takeoff height
  land_speed_mps: 0.3         # LAND descent rate of the reference
  landed_height_m: 0.05       # landed: this close to the ground ...
  landed_speed_mps: 0.15      # ... slower than this ...
  landed_time_s: 0.5          # ... for this long -> DISARMED
  blind_descent_speed_mps: 0.3   # blind (no mocap) sink rate, and the time-to-ground estimate
  blind_landing_margin_s: 2.0    # keep descending this long past the estimated touchdown
  blind_descent:
    speed_gain_per_s: 2.0     # convergence of the dead-reckoned sink rate
    min_thrust_ratio: 0.8     # thrust bounds, as fractions of the hover estimate
    max_thrust_ratio: 1.1
  # Attitude mode: the flight controller flies the vehicle; its ahrs.Solution says it is alive.
  # Older than can.ahrs_timeout_ms: a warning and a counter only. Then:
  ahrs_hold_ms: 500           # older than this in TAKEOFF or MISSION -> HOLD (fresh again: resumable)
  ahrs_land_ms: 1500          # older than this -> LAND
  fc_lost_ms: 5000            # and the FC's NodeStatus silent too (can.node_offline_ms): motors stopped;
                              # longer than the bus outages a flight rides through (an interface
                              # restarted, a bus-off recovery: 3 s in docs/fault-matrix.md)
  esc_failure_action: land    # land | stop: what an ESC offline or failing in flight does
  deadline_miss_limit: 20     # more deadline misses than this in one RT loop within a window: a
                              # burst (a warning). 20 of a 100 Hz loop's 100 cycles: a loop that
                              # cannot keep up misses them all; stalls of the machine (10-40 ms,
                              # a few a second on a shared VM host) miss a few, and what they
                              # delay is judged by the freshness failsafes above. Judged per
                              # loop: one stall of every thread counts once per loop
  deadline_window_s: 1.0
  deadline_land_windows: 3    # bursts in this many consecutive windows -> LAND (1: the first burst)
  geofence:                   # box in the mocap frame W (ENU), m
    min_m: [-3.0, -3.0, -0.5]
    max_m: [3.0, 3.0, 2.5]
    hold_s: 2.0               # hold at the fence this long, then land

# The reference generator outside MISSION.
reference:
  takeoff_speed_mps: 0.5      # climb rate of the TAKEOFF reference
  yaw_rad: 0.0                # heading held (ENU, from +x)
  hover_filter_s: 1.0         # time constant of the hover-thrust estimate (blind descent)

# DroneCAN on SocketCAN.
can:
  backend: socketcan          # socketcan (the default, the only way to a vehicle) | memory: an
                              # in-process bus to a listener, for lfc-bench on a kernel without
                              # CAN only (docs/benchmarks.md); lfcd --can-backend overrides it
  interface: vcan0            # can0 on the vehicle (systemd/network/80-lfc-can0.network: 1 Mbit/s);
                              # vcan0 for the SocketCAN SIL; mcast:B (B = 0..255): the DroneCAN UDP
                              # multicast bus 239.65.82.B:57732 (spec 4.2), SIL on any kernel, a
                              # bus per simulated vehicle (docs/dronecan.md "Transports")
  mcast_interface: 127.0.0.1  # mcast:B only: IPv4 address of the interface to join and send on
  mcast_ttl: 0                # mcast:B only: 0 keeps frames on this host, 1 reaches the local
                              # segment (an AP_Periph or the GUI Tool on another machine)
  node_id: 100                # lfcd's node ID (1..127)
  fc_node_id: 10              # the flight controller (ahrs.Solution, onboard attitude loop)
  esc_node_ids: [20, 21, 22, 23]  # ESC i reports esc_index i
  command_priority: 0         # AttitudeSetpoint / RawCommand priority (0 = highest, as PX4)
  ahrs_timeout_ms: 100        # ahrs.Solution older than this: late (attitude mode: a warning, then
                              # flight.ahrs_hold_ms / ahrs_land_ms); motors mode: AHRS offline
  node_offline_ms: 3000       # NodeStatus silence: node offline (DroneCAN spec)
  esc_status_timeout_ms: 1200 # esc.Status older than this: ESC offline (PX4)
  esc_max_error_increase: 10  # ESC error_count growing faster than this per second: unhealthy
  idle_command: 0.05          # motor command fraction while ARMED on the ground

telemetry:
  rate_hz: 10                 # odom, reference, setpoint; mode on change and at 1 Hz; health at 2 Hz
  stats_log_period_s: 10      # one log line per thread with its deadline statistics
  trajectory_file: ""         # "" = none; else a CSV (lfc-scenario's columns) for scripts/plot-scenario
  stage_stamps_file: ""       # "" = off; else per-stage stamps (ns) of every mocap sample that drove
                              # a CAN command, for lfc-bench; lfcd --stage-stamps FILE overrides it

# The onboard flight log (docs/dds.md "Onboard flight logs"): one MCAP per flight, rosbag2's ros2
# profile, zstd chunks; every topic lfcd publishes at full rate, the mocap, commands and obstacles
# it takes, written by a non-RT thread. A full disk or an unwritable folder stops the logging with
# a warning, never the daemon.
logging:
  enabled: true
  folder: /var/log/lfc        # <UTC start>_<vehicle>[_partN].mcap; created when missing
  pre_arm_s: 5                # what came before arming (kept in memory), 0..600
  post_disarm_s: 5            # logged on after disarming, 0..600; arming again meanwhile continues the file
  max_file_mb: 1024           # a file reaching this is closed, 1..1e6
  rotate: true                # true: the flight goes on in the next part; false: logging stops there
  keep_files: 100             # the oldest logs in the folder beyond this many are deleted; 0 keeps all
  min_free_mb: 200            # less free space than this: no new file, a warning

# DDS (lfc/dds/config.hpp): domain, QoS profile file, topic names, the mocap input chain.
dds:
  domain_id: 0
  topic_prefix: rt/lfc
  mocap:
    topic: rt/vrpn_mocap/lfc1/pose
    input_frame: enu          # enu (ROS) | ned
    stamp_mode: synced        # capture stamps on a synchronised clock (same host in SIL)
    max_age_ms: 100           # older at arrival: rejected as stale
    max_jump_m: 0.2           # implausible jumps are rejected
    latency_compensation: true
  # The obstacles the reference generator avoids (lfc/dds/obstacle_input.hpp): the ObstacleArray
  # on <topic_prefix>/obstacles, the obstacle rigid bodies the mocap tracks (one PoseStamped topic
  # each), or both, merged into one set of at most 32: the array's obstacles first, then the live
  # bodies; a body replaces the array's obstacle of its id. Each body goes through the vehicle's
  # mocap chain as configured above (NaN, stale, jump checks: rejected samples are counted, in the
  # stats file's obstacles.bodies, and logged at most once a second; velocity from the same
  # Kalman filter; latency compensation).
  obstacles:
    source: both              # array | bodies | both: what lfcd reads (both: the array, and the
                              # bodies when any is listed)
    body_timeout_ms: 500      # a body without an accepted pose stays at its last estimate this long,
                              # then is dropped with one log line until its next pose; at least two
                              # mocap periods (20 ms at 100 Hz), at most 10000
    bodies: []                # one flow mapping per rigid body, e.g.
    # - {topic: rt/vrpn_mocap/pole1/pose,  # its PoseStamped topic (rt/..., not dds.mocap.topic)
    #    id: 101,                          # unique among the bodies
    #    shape: cylinder,                  # cylinder (vertical, centred on the pose) | sphere
    #    radius_m: 0.35,                   # its physical radius
    #    height_m: 2.4,                    # a cylinder's full height (default 2; spheres: unused)
    #    detection_radius_m: 0.75,         # the avoidance zone's radius from the centre (>= radius_m)
    #    zone_gain_mps: [6, 6, 0],         # a_x, a_y, a_z of the paper's eq. 15: added velocity, [0, 10]
    #    zone_extent_m: [0.18, 0.18, 0.18]}  # c_x, c_y, c_z of eq. 15: the zone's extent, (0, 100]
  # Commands (lfc/dds/command_validator.hpp, lfc/dds/replay_guard.hpp); the defaults:
  # commands:
  #   replay_protection: true   # per client_id, a repeated or older request_id is rejected, and
  #                             # so is a stamp outside the window (docs/dds.md "Replays")
  #   stamp_window_ms: 5000     # |vehicle clock - command stamp| allowed, (0, 600000]: keep the
  #                             # operator's clock synchronised (chrony)
  # DDS Security (docs/dds.md "Security", scripts/lfc-keystore). Absent: DDS unauthenticated, as
  # lfcd's start-up line says. A refused enclave (missing or unreadable file, expired, wrongly
  # signed) stops lfcd at start with the file and the reason, exit status 2.
  # security:
  #   enclave: /etc/lfc/enclaves/lfc   # the vehicle's enclave folder (relative: beside this file)
  #   mocap: protected                 # protected: poses only from the keystore's mocap enclave;
  #                                    # open: mocap and obstacle bodies read without security, for
  #                                    # a driver outside the keystore (lfc-keystore init --mocap open)

# A fleet (docs/guidance.md "A fleet", docs/dds.md "A fleet on DDS"): several vehicles, each its
# own lfcd on its own companion computer, in consensus formation around one virtual leader.
fleet:
  name: ""                    # this vehicle's name; "" = a single vehicle (topics rt/lfc/...). With a
                              # name every dds topic lives under rt/<name>/lfc (ROS 2 namespace), the
                              # roster (names, offsets, graph, vehicles) is the mission's fleet:
                              # section, and the others' rt/<member>/lfc/odom is read
  command_topic: rt/fleet/command  # the fleet's shared lfc_msgs/FleetCommand topic (to all or some)
  stale_ms: 300               # a member's odometry older than this (its stamp: clocks synchronized,
  min_rate_hz: 5              # chrony/PTP) or slower than this: stale, kept as an obstacle at its last
  rate_window_s: 1.0          # position and velocity, its radius growing by stale_growth_mps per
  stale_growth_mps: 0.5       # second of age up to stale_max_growth_m; never a consensus neighbour
  stale_max_growth_m: 1.0
  max_future_ms: 50           # an odometry stamp later than its receipt by more: rejected (counted)
  max_start_delay_s: 60       # a fleet start_trajectory's start_time at most this far ahead

# JSON statistics written at exit ("" = none): deadline misses, mocap-to-CAN latency, mission
# tracking figures, allocation-guard violations.
stats_file: ""
