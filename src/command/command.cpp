#include "lfc/command/command.hpp"

namespace lfc::command {

std::string_view to_string(CommandKind k) noexcept {
  switch (k) {
    case CommandKind::Arm: return "arm";
    case CommandKind::Disarm: return "disarm";
    case CommandKind::Takeoff: return "takeoff";
    case CommandKind::Land: return "land";
    case CommandKind::StartTrajectory: return "start_trajectory";
    case CommandKind::StopTrajectory: return "stop_trajectory";
    case CommandKind::Kill: return "kill";
    case CommandKind::Unknown: break;
  }
  return "unknown";
}

CommandKind command_kind_from_string(std::string_view s) noexcept {
  for (std::uint8_t k = 1; k <= 7; ++k) {
    if (to_string(static_cast<CommandKind>(k)) == s) return static_cast<CommandKind>(k);
  }
  return CommandKind::Unknown;
}

}  // namespace lfc::command
