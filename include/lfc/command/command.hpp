#pragma once
// A command as lfc sees it once it left the wire, and its acknowledgement: trivially copyable
// values (lfc/common/values.hpp forms) that the command thread hands the reference generator
// through an SPSC queue. The DDS edge (lfc/dds/conversions.hpp) converts lfc_msgs/Command and
// lfc_msgs/CommandAck; the gate (validator.hpp, replay_guard.hpp) judges them before the state
// machine sees them.

#include "lfc/common/values.hpp"

#include <cstdint>
#include <string_view>

namespace lfc::command {

/// The command kinds (values = lfc_msgs::msg::Command_Constants).
enum class CommandKind : std::uint8_t {
  Unknown = 0,
  Arm = 1,
  Disarm = 2,
  Takeoff = 3,
  Land = 4,
  StartTrajectory = 5,
  StopTrajectory = 6,
  Kill = 7,
};
[[nodiscard]] std::string_view to_string(CommandKind k) noexcept;
/// Parses "arm", "takeoff", "start_trajectory"...; Unknown when not a kind.
[[nodiscard]] CommandKind command_kind_from_string(std::string_view s) noexcept;

/// One command as received. Stamps: CLOCK_MONOTONIC unless named otherwise.
struct CommandRequest {
  std::uint32_t request_id = 0;
  std::uint64_t client_id = 0;       ///< the sender; 0 = none (refused by the replay guard)
  std::int64_t stamp_ns = 0;         ///< the sender's CLOCK_REALTIME stamp; to_msg() stamps now when 0
  CommandKind kind = CommandKind::Unknown;
  std::uint8_t raw_kind = 0;         ///< as received (Unknown kinds keep their number here)
  double altitude_m = 0.0;           ///< Takeoff
  FixedText<65> trajectory;          ///< StartTrajectory
  Vec3 target_W_m{};                 ///< StartTrajectory
  double speed_mps = 0.0;            ///< StartTrajectory
  double duration_s = 0.0;           ///< StartTrajectory; 0 = until stopped
  std::int64_t receive_stamp_ns = 0;
  /// StartTrajectory of a fleet command (lfc_msgs/FleetCommand): the virtual leader's t = 0 as
  /// the sender's CLOCK_REALTIME (0: an ordinary command, t = 0 when accepted), and the same
  /// instant on this host's CLOCK_MONOTONIC (set by lfcd's command thread).
  std::int64_t start_realtime_ns = 0;
  std::int64_t start_mono_ns = 0;
  bool fleet = false;  ///< came on the fleet's command topic
};

/// The answer to one request (lfc_msgs/CommandAck).
struct CommandAck {
  std::uint32_t request_id = 0;
  std::uint64_t client_id = 0;
  std::uint8_t raw_kind = 0;
  bool accepted = false;
  FixedText<129> reason;  ///< empty when accepted
};

}  // namespace lfc::command
