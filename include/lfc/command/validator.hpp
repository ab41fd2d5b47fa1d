#pragma once
// Command validation, pure (no DDS): the first gate a Command passes before the daemon's state
// machine sees it. Rejects unknown kinds, NaN/inf numbers and values outside the configured
// limits, with a reason that names the field, its value and the allowed range, e.g.
//   "altitude_m 7.5 is outside [0.2, 3]".
// Whether a valid command is acceptable now (e.g. takeoff while disarmed) is the state
// machine's decision, not this class's.
//
// RT-safe validate() (snprintf into a fixed buffer, no allocation); constructor throws
// std::invalid_argument on inconsistent limits.

#include "lfc/common/config.hpp"
#include "lfc/command/replay_guard.hpp"
#include "lfc/command/command.hpp"

namespace lfc::command {

struct CommandLimits {
  double min_altitude_m = 0.2;
  double max_altitude_m = 3.0;
  double max_speed_mps = 2.0;
  double max_duration_s = 600.0;
  Vec3 arena_min_W_m{-5.0, -5.0, 0.0};  // START_TRAJECTORY targets must lie inside
  Vec3 arena_max_W_m{5.0, 5.0, 3.0};
  ReplayConfig replay;  // replay_protection, stamp_window_ms (replay_guard.hpp)

  /// The number keys of `dds.commands` and their ranges: loading and the validator's
  /// consistency check both use this table.
  static const std::array<lfc::config::NumberKey<CommandLimits>, 4>& number_keys();
};

/// Reads a `commands` section (keys = field names, arena_*_W_m as [x, y, z], replay_protection
/// and stamp_window_ms for `replay`).
CommandLimits command_limits_from_section(const lfc::config::Section& s);

class CommandValidator {
 public:
  explicit CommandValidator(const CommandLimits& limits);
  /// Returns true when `c` is well-formed; otherwise false with `reason` filled. RT-safe.
  bool validate(const CommandRequest& c, FixedText<129>& reason) const noexcept;
  [[nodiscard]] const CommandLimits& limits() const noexcept { return limits_; }

 private:
  CommandLimits limits_;
};

}  // namespace lfc::command
