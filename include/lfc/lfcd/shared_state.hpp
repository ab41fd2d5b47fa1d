#pragma once
// The values lfcd's threads hand each other, through lfc::rt::LatestValue (newest value, many
// readers) and lfc::rt::SpscQueue (commands, acks, transitions). Each is a small trivially
// copyable struct: vectors and quaternions travel in lfc's value forms (lfc/common/values.hpp:
// Vec3, and Quat in w, x, y, z order); eig()/arr() convert at the math's edges.
//
//   MocapState       mocap_input         -> reference_generator, telemetry (values.hpp; the
//                                          reference carries it on to the position loop)
//   ReferenceState   reference_generator -> position_loop, telemetry
//   AttitudeCommand  position_loop       -> can_interface, telemetry
//   BusHealth        can_interface       -> reference_generator, telemetry
//   OutputOverride   command / supervisor -> can_interface (kill and shutdown bypass the chain)
//   SupervisorState  supervisor          -> reference_generator (deadline-miss count)
//   StageStamps      can_interface       -> supervisor (stage_stamps_file; SpscQueue)
//
// Frames: W ENU, B FLU. Stamps: CLOCK_MONOTONIC ns. "Unset" is the default-constructed value;
// each struct says what its zero means.

#include "lfc/common/eigen_edge.hpp"
#include "lfc/common/values.hpp"
#include "lfc/flight/state_machine.hpp"

#include <array>
#include <cstdint>

namespace lfc::lfcd {

using Arr3 = Vec3;
using Quat4 = Quat;  ///< w, x, y, z

/// The newest accepted mocap sample (lfc::MocapState, values.hpp), written by the mocap thread.
using lfc::MocapState;

/// The flight state and the reference for the position loop. stamp_ns == 0: not yet.
struct ReferenceState {
  flight::State state = flight::State::kDisarmed;
  flight::Action action = flight::Action::kMotorsOff;
  flight::Target target = flight::Target::kNone;
  flight::Failsafe failsafe = flight::Failsafe::kNone;
  flight::Reason last_reason = flight::Reason::kNone;
  std::uint32_t transitions = 0;
  std::uint32_t ahrs_late_events = 0;  ///< attitude mode: times the FC's ahrs.Solution became late
  std::uint32_t deadline_bursts = 0;   ///< windows with more deadline misses than the limit
  Arr3 pos_W_m{};   ///< reference r (LFC output in MISSION)
  Arr3 vel_W_mps{};
  Arr3 acc_W_mps2{};
  double yaw_rad = 0.0;
  Arr3 ideal_pos_W_m{};  ///< the virtual leader (MISSION), else = pos_W_m
  Arr3 ideal_vel_W_mps{};
  Arr3 obstacle_vel_W_mps{};  ///< V_ob
  std::uint32_t obstacles_in_zone = 0;
  /// Obstacles closing faster than the reference may move away (guidance::LfcState
  /// overrun_obstacles, MISSION): the keep-out cannot be held against them this cycle.
  std::uint32_t obstacles_overrun = 0;
  std::uint32_t overrun_events = 0;  ///< times obstacles_overrun became non-zero, cumulative
  /// The mocap sample this reference was computed from, as the mocap thread handed it over (the
  /// chain's stamps travel in it); its velocity is zero unless vel_valid.
  MocapState mocap{};
  bool mocap_fresh = false;
  std::int64_t stamp_ns = 0;      ///< start of the cycle that built this reference
  std::int64_t generated_ns = 0;  ///< the reference was complete, just before its hand-over
};

/// What the CAN interface sends. armed false: explicit stop.
struct AttitudeCommand {
  bool armed = false;            ///< motors may spin
  bool idle = false;             ///< armed on the ground: idle command, no attitude control
  flight::Action action = flight::Action::kMotorsOff;
  Quat4 q_WB_des{1.0, 0.0, 0.0, 0.0};
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  ///< ENU/FLU Z-Y-X of q_WB_des
  double thrust_N = 0.0;
  double thrust_fraction = 0.0;  ///< of the vehicle's maximum collective thrust
  Arr3 force_W_N{};
  bool saturated = false;
  /// The orientation of the sample at the head of the chain, as measured, and its capture
  /// time: motors mode flies on it when the ahrs.Solution is stale (OutputStage).
  Quat4 q_WB_mocap{1.0, 0.0, 0.0, 0.0};
  std::int64_t mocap_capture_ns = 0;
  std::int64_t mocap_receive_ns = 0;  ///< of the sample at the head of the chain
  std::int64_t mocap_sent_realtime_ns = 0;  ///< its header stamp (sender's CLOCK_REALTIME)
  std::int64_t reference_generated_ns = 0;  ///< ReferenceState::generated_ns it was built on
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;          ///< start of the position-loop cycle
  std::int64_t position_done_ns = 0;  ///< the command was complete, just before its hand-over
};

inline constexpr std::size_t kMaxEscs = 8;


/// The bus as the CAN interface sees it. stamp_ns == 0: the CAN thread has not run yet.
struct BusHealth {
  bool attitude_online = false;  ///< attitude mode: the FC (ahrs fresh, NodeStatus online);
                                 ///< motors mode: ahrs.Solution fresh
  bool escs_online = false;
  bool escs_healthy = false;
  std::int64_t ahrs_age_ns = 0;
  std::int64_t ahrs_stamp_ns = 0;  ///< monotonic receive time of the last ahrs.Solution (0 = none)
  std::uint8_t esc_count = 0;
  std::array<EscReport, kMaxEscs> escs{};
  bool fc_node_online = false;
  std::uint8_t fc_health = 0;
  std::uint32_t rx_malformed = 0;
  std::uint32_t tx_failures = 0;
  bool link_up = true;
  std::int64_t stamp_ns = 0;  ///< the CAN cycle's clock reading these figures were computed at
};

/// Bypass of the chain for the two things that must not wait for the next mocap sample.
struct OutputOverride {
  bool kill = false;      ///< operator kill: stop now (the state machine follows)
  bool shutdown = false;  ///< daemon stopping: stop now and keep stopping
};

struct SupervisorState {
  std::uint64_t deadline_misses = 0;  ///< over the four RT threads, cumulative
  /// Each RT thread's cumulative missed deadlines, in the monitor board's order (the state
  /// machine judges them per loop).
  std::array<std::uint64_t, flight::kMaxLoops> loop_misses{};
  std::uint32_t faults = 0;           ///< OR of the four monitors' Fault masks
};

/// Where one mocap sample's way through the chain stood, for the latency benchmark: pushed by
/// the CAN interface for the first command built on each new sample once its transfer was
/// written. CLOCK_MONOTONIC ns except sent_realtime_ns.
struct StageStamps {
  std::int64_t sent_realtime_ns = 0;  ///< the sample's header stamp (the publisher's send stamp)
  std::int64_t dds_receive_ns = 0;    ///< taken from DDS (mocap_input)
  std::int64_t reference_ns = 0;      ///< reference generated (reference_generator)
  std::int64_t position_ns = 0;       ///< position loop done (position_loop)
  std::int64_t can_write_ns = 0;      ///< the command transfer's last frame written (can_interface)
};

/// One state-machine answer for the command thread to acknowledge.
struct CommandAnswer {
  std::uint32_t request_id = 0;
  std::uint64_t client_id = 0;  ///< echoed in the ack (lfc/command/replay_guard.hpp)
  std::uint8_t raw_kind = 0;
  bool accepted = false;
  const char* reason = "";  ///< static text (flight::to_string)
};

}  // namespace lfc::lfcd
