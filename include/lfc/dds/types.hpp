#pragma once
// lfc::dds value types: what the rest of lfc sees of DDS. Generated DDS types (geometry_msgs::,
// nav_msgs::, lfc_msgs::) stop at the adapter (conversions.hpp); every type here is a small,
// trivially copyable value so the real-time threads can pass it through SPSC queues and
// latest-value buffers without allocating.
//
// Frames: W is the world frame, ENU (z up); B is the body frame, FLU (thrust along +z_B).
// Stamps: *_stamp_ns are CLOCK_MONOTONIC (lfc::mono_now_ns()) unless the name says otherwise
// (capture_realtime_ns is the sender's CLOCK_REALTIME stamp, carried as received).
// "Unset" is written down per field; a default-constructed value is a valid "nothing yet".

#include "lfc/common/values.hpp"
#include "lfc/mocap/filter.hpp"  // MocapCounters (rt/lfc/health)

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lfc::dds {

using lfc::FixedText;  // values.hpp

// One processed mocap pose of the vehicle's rigid body is lfc::MocapState (values.hpp): the
// processor writes it, the mocap thread hands it on as it is.
using lfc::MocapState;

// Obstacles are lfc::Obstacle / lfc::ObstacleSet (values.hpp), from the DDS edge on.
using lfc::kMaxObstacles;
using lfc::Obstacle;
using lfc::ObstacleSet;
using lfc::ObstacleShape;

// Commands and their acks are lfc::command::CommandRequest / CommandAck (lfc/command/command.hpp):
// conversions.hpp converts them at the DDS edge.

/// Vehicle state for rt/lfc/odom (nav_msgs/msg/Odometry).
struct StateOut {
  std::int64_t stamp_ns = 0;
  Vec3 pos_W_m{};
  Vec3 vel_W_mps{};  // published in B as ROS requires
  Quat q_WB = kIdentityQuat;
  Vec3 omega_B_radps{};
};

/// rt/lfc/reference (lfc_msgs/msg/Reference).
struct ReferenceOut {
  std::int64_t stamp_ns = 0;
  Vec3 pos_W_m{};
  Vec3 vel_W_mps{};
  Vec3 acc_W_mps2{};
  double yaw_rad = 0.0;
  Vec3 ideal_pos_W_m{};
  Vec3 ideal_vel_W_mps{};
  Vec3 obstacle_vel_W_mps{};
  std::uint32_t obstacles_in_zone = 0;
};

/// rt/lfc/setpoint (lfc_msgs/msg/PositionSetpoint).
struct SetpointOut {
  std::int64_t stamp_ns = 0;
  double thrust_N = 0.0;
  Quat q_WB_des = kIdentityQuat;
  Vec3 force_W_N{};
  double yaw_rate_radps = 0.0;
  bool saturated = false;
};

/// Flight modes (values = lfc_msgs::msg::FlightMode_Constants).
enum class FlightModeKind : std::uint8_t {
  Disarmed = 0, Armed = 1, Takeoff = 2, Hover = 3, Trajectory = 4, Landing = 5, Failsafe = 6,
  Killed = 7,
};
[[nodiscard]] std::string_view to_string(FlightModeKind m) noexcept;

/// rt/lfc/mode (lfc_msgs/msg/FlightMode).
struct FlightModeOut {
  std::int64_t stamp_ns = 0;
  FlightModeKind mode = FlightModeKind::Disarmed;
  FixedText<129> reason;
};

struct ThreadStatsOut {
  FixedText<33> name;
  double period_s = 0.0;
  std::uint64_t cycles = 0;
  std::uint64_t deadline_misses = 0;
  double wakeup_latency_mean_us = 0.0;
  double wakeup_latency_max_us = 0.0;
  double exec_time_max_us = 0.0;
  std::uint32_t faults = 0;
};

struct CanNodeOut {
  std::uint8_t node_id = 0;
  std::uint8_t health = 0;
  std::uint8_t mode = 0;
  std::uint32_t uptime_sec = 0;
  double age_s = 0.0;
  bool online = false;
};



/// rt/lfc/health (lfc_msgs/msg/Health). Arrays hold `*_count` valid entries.
struct HealthOut {
  std::int64_t stamp_ns = 0;
  std::array<ThreadStatsOut, 16> threads{};
  std::size_t thread_count = 0;
  std::array<CanNodeOut, 16> can_nodes{};
  std::size_t can_node_count = 0;
  std::array<EscReport, 8> escs{};  ///< lfc/common/values.hpp
  std::size_t esc_count = 0;
  mocap::MocapStatusOut mocap;  ///< lfc/mocap/filter.hpp
  std::uint32_t faults = 0;
  FixedText<257> fault_text;
};

}  // namespace lfc::dds
