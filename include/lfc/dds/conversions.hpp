#pragma once
// Conversions between generated DDS types and lfc::dds value types: the one place generated
// types meet the rest of lfc. ROS 2 field layouts; stamps in headers are CLOCK_REALTIME (what
// ROS 2 nodes use); internal stamps are CLOCK_MONOTONIC.
//
// RT-safety: every function here is RT-safe (no allocation beyond a message's own string
// members, which stay within capacity once a message object is reused), except where noted.

#include "lfc/command/command.hpp"
#include "lfc/dds/types.hpp"

#include "builtin_interfaces/msg/Time.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "lfc_msgs/msg/Command.h"
#include "lfc_msgs/msg/CommandAck.h"
#include "lfc_msgs/msg/FlightMode.h"
#include "lfc_msgs/msg/Health.h"
#include "lfc_msgs/msg/ObstacleArray.h"
#include "lfc_msgs/msg/PositionSetpoint.h"
#include "lfc_msgs/msg/Reference.h"
#include "nav_msgs/msg/Odometry.h"

#include "lfc/mocap/filter.hpp"

#include <cstdint>
#include <string>

namespace lfc::dds {

[[nodiscard]] builtin_interfaces::msg::Time to_time_msg(std::int64_t realtime_ns) noexcept;
[[nodiscard]] std::int64_t from_time_msg(const builtin_interfaces::msg::Time& t) noexcept;
/// A CLOCK_MONOTONIC instant on CLOCK_REALTIME, using the two clocks' current offset.
[[nodiscard]] std::int64_t mono_to_realtime_ns(std::int64_t mono_ns) noexcept;
/// A CLOCK_REALTIME stamp on CLOCK_MONOTONIC (the inverse of mono_to_realtime_ns).
[[nodiscard]] std::int64_t realtime_to_mono_ns(std::int64_t realtime_ns) noexcept;

// --- inputs -----------------------------------------------------------------------------------

/// A received PoseStamped as a mocap::RawPose (no checks: the mocap::MocapProcessor does them).
[[nodiscard]] mocap::RawPose raw_pose_from_msg(const geometry_msgs::msg::PoseStamped& m, std::int64_t receive_mono_ns,
                                        std::int64_t receive_realtime_ns) noexcept;
/// Fills a PoseStamped (simulator, lfc-topic pub, tests). Allocates only if frame_id grows.
void to_msg(const Eigen::Vector3d& pos_W_m, const Eigen::Quaterniond& q_WB, std::int64_t stamp_realtime_ns,
            const std::string& frame_id, geometry_msgs::msg::PoseStamped& m);

/// Converts and checks an obstacle array. Returns nullptr when every obstacle is usable, or a
/// static reason ("obstacle 2: radius_m must be finite and > 0") and leaves `out` with the
/// obstacles before the bad one. Stamps mapped with realtime_to_mono_ns.
const char* obstacles_from_msg(const lfc_msgs::msg::ObstacleArray& m, ObstacleSet& out) noexcept;
void to_msg(const ObstacleSet& in, const std::string& frame_id, lfc_msgs::msg::ObstacleArray& m);

/// A Command as received; validation is command::CommandValidator's job.
[[nodiscard]] command::CommandRequest command_from_msg(const lfc_msgs::msg::Command& m, std::int64_t receive_mono_ns) noexcept;
void to_msg(const command::CommandRequest& in, lfc_msgs::msg::Command& m);
void to_msg(const command::CommandAck& in, lfc_msgs::msg::CommandAck& m);
[[nodiscard]] command::CommandAck ack_from_msg(const lfc_msgs::msg::CommandAck& m);

// --- outputs ----------------------------------------------------------------------------------

/// Odometry: pose in world_frame_id (ENU), twist in body_frame_id (FLU, v_B = R_WB^T v_W).
void to_msg(const StateOut& in, const std::string& world_frame_id, const std::string& body_frame_id,
            nav_msgs::msg::Odometry& m);
[[nodiscard]] StateOut state_from_msg(const nav_msgs::msg::Odometry& m);
void to_msg(const ReferenceOut& in, const std::string& frame_id, lfc_msgs::msg::Reference& m);
void to_msg(const SetpointOut& in, const std::string& frame_id, lfc_msgs::msg::PositionSetpoint& m);
void to_msg(const FlightModeOut& in, lfc_msgs::msg::FlightMode& m);
/// Not RT-safe: resizes the message's sequences.
void to_msg(const HealthOut& in, lfc_msgs::msg::Health& m);

}  // namespace lfc::dds
