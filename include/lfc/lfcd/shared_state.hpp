#pragma once
// The values lfcd's threads hand each other, through lfc::rt::LatestValue (newest value, many
// readers) and lfc::rt::SpscQueue (commands, acks, transitions). Each is a small trivially
// copyable struct: Eigen types are not trivially copyable, so vectors travel as std::array
// (x, y, z) and quaternions as (w, x, y, z); eig()/arr() convert at the edges.
//
//   MocapState       mocap_input         -> reference_generator, position_loop, telemetry
//   ReferenceState   reference_generator -> position_loop, telemetry
//   AttitudeCommand  position_loop       -> can_interface, telemetry
//   BusHealth        can_interface       -> reference_generator, telemetry
//   OutputOverride   command / supervisor -> can_interface (kill and shutdown bypass the chain)
//   SupervisorState  supervisor          -> reference_generator (deadline-miss count)
//   StageStamps      can_interface       -> supervisor (stage_stamps_file; SpscQueue)
//
// Frames: W ENU, B FLU. Stamps: CLOCK_MONOTONIC ns. "Unset" is the default-constructed value;
// each struct says what its zero means.

#include "lfc/flight/state_machine.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

namespace lfc::lfcd {

using Arr3 = std::array<double, 3>;
using Quat4 = std::array<double, 4>;  ///< w, x, y, z

inline Eigen::Vector3d eig(const Arr3& a) noexcept { return {a[0], a[1], a[2]}; }
inline Arr3 arr(const Eigen::Vector3d& v) noexcept { return {v.x(), v.y(), v.z()}; }
inline Eigen::Quaterniond eigq(const Quat4& q) noexcept { return {q[0], q[1], q[2], q[3]}; }
inline Quat4 arrq(const Eigen::Quaterniond& q) noexcept { return {q.w(), q.x(), q.y(), q.z()}; }

/// The newest accepted mocap sample. seq == 0: nothing received yet.
struct MocapState {
  Arr3 pos_W_m{};
  Arr3 vel_W_mps{};
  Quat4 q_WB{1.0, 0.0, 0.0, 0.0};
  bool vel_valid = false;
  std::int64_t receive_ns = 0;   ///< taken from DDS
  std::int64_t sent_realtime_ns = 0;  ///< the sample's header stamp as sent (sender's CLOCK_REALTIME)
  std::int64_t valid_at_ns = 0;  ///< instant pos_W_m refers to (latency-compensated)
  std::uint64_t seq = 0;
  double rate_hz = 0.0;          ///< measured arrival rate
  std::uint64_t rejected = 0;    ///< samples refused (NaN, jump, stale, ...)
};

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
  // The mocap sample this reference was computed from (the chain's stamp).
  Arr3 mocap_pos_W_m{};
  Arr3 mocap_vel_W_mps{};
  Quat4 mocap_q_WB{1.0, 0.0, 0.0, 0.0};
  std::int64_t mocap_receive_ns = 0;
  std::int64_t mocap_valid_at_ns = 0;
  std::int64_t mocap_sent_realtime_ns = 0;  ///< header stamp of that sample (sender's CLOCK_REALTIME)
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
  std::int64_t mocap_receive_ns = 0;  ///< of the sample at the head of the chain
  std::int64_t mocap_sent_realtime_ns = 0;  ///< its header stamp (sender's CLOCK_REALTIME)
  std::int64_t reference_generated_ns = 0;  ///< ReferenceState::generated_ns it was built on
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;          ///< start of the position-loop cycle
  std::int64_t position_done_ns = 0;  ///< the command was complete, just before its hand-over
};

inline constexpr std::size_t kMaxEscs = 8;

struct EscHealth {
  bool online = false;
  std::uint32_t error_count = 0;
  std::int32_t rpm = 0;
  float voltage_V = 0.0F;
  float current_A = 0.0F;
  float temperature_K = 0.0F;
  std::uint8_t power_rating_pct = 0;
  std::int64_t age_ns = 0;
};

/// The bus as the CAN interface sees it. stamp_ns == 0: the CAN thread has not run yet.
struct BusHealth {
  bool attitude_online = false;  ///< attitude mode: the FC (ahrs fresh, NodeStatus online);
                                 ///< motors mode: ahrs.Solution fresh
  bool escs_online = false;
  bool escs_healthy = false;
  std::int64_t ahrs_age_ns = 0;
  std::int64_t ahrs_stamp_ns = 0;  ///< monotonic receive time of the last ahrs.Solution (0 = none)
  std::uint8_t esc_count = 0;
  std::array<EscHealth, kMaxEscs> escs{};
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
  std::uint8_t raw_kind = 0;
  bool accepted = false;
  const char* reason = "";  ///< static text (flight::to_string)
};

}  // namespace lfc::lfcd
