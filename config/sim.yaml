# lfc-sim: the simulated vehicle and mocap system on the other side of DDS and SocketCAN.
# Units are in the key names (s, ms, Hz, m, rad). Unknown keys are errors.

# The scenario (config/sim-scenarios/<name>.yaml or a path) gives the vehicle
# (config/vehicles), the gains of the flight controller's onboard attitude loop (its
# `attitude:` gains), the obstacles and the start point (x, y; the vehicle starts on the ground).
scenario: experiment_arc
fleet_vehicle: ""          # a fleet scenario's vehicle NAME: start at its start_m (its slot at t = 0)
ground_z_m: 0.0            # m, height of the floor in the mocap frame
physics_rate_hz: 400       # Hz, plant (RK4) and the flight controller's onboard attitude loop
io_rate_hz: 100            # Hz, bus and mocap ticks; the physics runs 400/100 = 4 substeps per tick
                           # (on the one-CPU test guest a system call costs ~150-250 us)
obstacles_rate_hz: 10      # Hz, ObstacleArray publication (mocap bodies go at mocap.rate_hz)
obstacles_clock: start     # start: the scenario's obstacles move from lfc-sim's start | command:
                           # they rest at their t = 0 state until `obstacles_start` on stdin
trajectory_rate_hz: 50     # Hz, rows of DIR/sim_trajectory.csv (the truth)

mocap:
  rate_hz: 100             # Hz, PoseStamped publication (Vicon in the paper: 100 Hz)
  latency_ms: 5            # ms, capture to publication (camera + processing, vendor: 1-7 ms)
  noise_pos_m: 0.0005      # m, std dev per axis (the paper's Vicon: 0.1 mm)
  noise_rot_rad: 0.001     # rad, std dev per axis
  dropout_probability: 0   # 0..1, each sample lost independently
  seed: 1                  # noise generator seed (runs are repeatable)

can:
  interface: vcan0               # the same bus as lfcd's can.interface: vcan0 (SocketCAN) | mcast:B
                                 # (DroneCAN UDP multicast, B = 0..255, docs/dronecan.md "Transports")
  mcast_interface: 127.0.0.1     # mcast:B only: IPv4 address of the interface to join and send on
  mcast_ttl: 0                   # mcast:B only: 0 keeps frames on this host
  fc_node_id: 10                 # flight controller: ahrs.Solution, onboard attitude loop
  esc_node_ids: [20, 21, 22, 23] # ESC i reports esc_index i and runs RawCommand entry i
  ahrs_rate_hz: 200              # Hz, ahrs.Solution (real FCs: >= 200 Hz; the guest demo uses 50)
  esc_status_rate_hz: 10         # Hz, esc.Status per ESC (Sapog: 10 Hz while running)
  esc_timeout_ms: 200            # ms, an ESC stops its motor without a fresh RawCommand (AP_Periph)
  setpoint_timeout_ms: 200       # ms, without a fresh AttitudeSetpoint the FC stops the motors on
                                 # the ground; in the air it flies the last setpoint on until
  offboard_loss_ms: 1000         # ms (PX4 COM_OF_LOSS_T), then descends level on its own at
  failsafe_descent_mps: 0.3      # m/s, and stops the motors at touchdown

# Same schema as lfcd's dds section (lfc/dds/config.hpp): both must agree on domain and topics.
dds:
  domain_id: 0
  topic_prefix: rt/lfc
  mocap:
    topic: rt/vrpn_mocap/lfc1/pose
  # DDS Security (docs/dds.md "Security"): with a secured lfcd, lfc-sim joins with an enclave
  # of role mocap (it publishes the poses and the obstacle array). Absent: DDS unauthenticated.
  # security:
  #   enclave: /path/to/keystore/enclaves/mocap
  # What carries the scenario's obstacles (lfcd reads the same section as what it takes):
  obstacles:
    source: both           # array: the ObstacleArray at obstacles_rate_hz | bodies: a PoseStamped
                           # per body below, with the vehicle's mocap rate, latency, noise and
                           # dropouts | both (the bodies when any is listed); --obstacles overrides
    bodies: []             # lfcd's entries (config/lfcd.yaml); body id k is the scenario's k-th
                           # obstacle (1-based, as in the array); the pose is its centre

# Scheduled faults (also typed on lfc-sim's stdin at run time, see lfc-sim --help):
#   {kind: mocap_dropout | mocap_latency | mocap_nan | mocap_jump | silent_node | failed_esc,
#    start_s: s, duration_s: s (0 = to the end), from: start | takeoff,
#    and the kind's own argument, required: node_id: 1..127 (silent_node), esc_index: 0..3
#    (failed_esc, esc_errors), latency_ms: 0..2000 (mocap_latency), jump_m: -100..100 (mocap_jump),
#    rate_hz: 1..1000 (mocap_rate), jitter_ms: 0..2000 (mocap_jitter); stdin takes the same ranges}
faults: []
