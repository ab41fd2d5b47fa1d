#include "lfc/command/validator.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace lfc::command {
namespace {

bool in_range(double v, double lo, double hi, const char* field, FixedText<129>& reason) {
  if (std::isfinite(v) && v >= lo && v <= hi) return true;
  std::snprintf(reason.chars.data(), reason.chars.size(), "%s %g is outside [%g, %g]", field, v, lo, hi);
  return false;
}

bool below_on_every_axis(const Vec3& lo, const Vec3& hi) {
  return lo[0] < hi[0] && lo[1] < hi[1] && lo[2] < hi[2];
}

}  // namespace

const std::array<lfc::config::NumberKey<CommandLimits>, 4>& CommandLimits::number_keys() {
  using lfc::config::Range;
  static const std::array<lfc::config::NumberKey<CommandLimits>, 4> keys{{
      {"min_altitude_m", &CommandLimits::min_altitude_m, Range{0.0, 100.0}},
      {"max_altitude_m", &CommandLimits::max_altitude_m, Range{0.0, 100.0}},
      {"max_speed_mps", &CommandLimits::max_speed_mps, Range{0.01, 50.0}},
      {"max_duration_s", &CommandLimits::max_duration_s, Range{0.0, 86400.0}},
  }};
  return keys;
}

CommandLimits command_limits_from_section(const lfc::config::Section& s) {
  using lfc::config::Range;
  CommandLimits l;
  lfc::config::read_numbers(s, l, CommandLimits::number_keys());
  l.arena_min_W_m = s.numbers<3>("arena_min_W_m", l.arena_min_W_m, Range{-1000.0, 1000.0});
  l.arena_max_W_m = s.numbers<3>("arena_max_W_m", l.arena_max_W_m, Range{-1000.0, 1000.0});
  l.replay.enabled = s.boolean("replay_protection", l.replay.enabled);
  l.replay.stamp_window_ms = s.number("stamp_window_ms", l.replay.stamp_window_ms, Range{0.0, 600000.0, true});
  if (l.min_altitude_m > l.max_altitude_m) throw s.error("min_altitude_m", "must not exceed max_altitude_m");
  if (!below_on_every_axis(l.arena_min_W_m, l.arena_max_W_m)) {
    throw s.error("arena_min_W_m", "must be below arena_max_W_m on every axis");
  }
  return l;
}

CommandValidator::CommandValidator(const CommandLimits& limits) : limits_(limits) {
  lfc::config::check_numbers(limits, CommandLimits::number_keys());  // KeyError (invalid_argument) naming the key
  if (!(limits.min_altitude_m <= limits.max_altitude_m)) {
    throw std::invalid_argument("CommandValidator: min_altitude_m " + lfc::config::format_number(limits.min_altitude_m) +
                                " is above max_altitude_m " + lfc::config::format_number(limits.max_altitude_m));
  }
  if (!below_on_every_axis(limits.arena_min_W_m, limits.arena_max_W_m)) {
    throw std::invalid_argument("CommandValidator: arena_min_W_m is not below arena_max_W_m on every axis");
  }
}

bool CommandValidator::validate(const CommandRequest& c, FixedText<129>& reason) const noexcept {
  reason.assign("");
  switch (c.kind) {
    case CommandKind::Unknown:
      std::snprintf(reason.chars.data(), reason.chars.size(),
                    "unknown command kind %u (known: 1 arm .. 7 kill)", static_cast<unsigned>(c.raw_kind));
      return false;
    case CommandKind::Takeoff:
      return in_range(c.altitude_m, limits_.min_altitude_m, limits_.max_altitude_m, "altitude_m", reason);
    case CommandKind::StartTrajectory: {
      if (c.trajectory.empty()) {
        reason.assign("trajectory name is empty");
        return false;
      }
      static constexpr const char* kAxis[] = {"target_m.x", "target_m.y", "target_m.z"};
      for (std::size_t i = 0; i < 3; ++i) {
        if (!in_range(c.target_W_m[i], limits_.arena_min_W_m[i], limits_.arena_max_W_m[i], kAxis[i], reason)) {
          return false;
        }
      }
      if (!in_range(c.speed_mps, 1e-3, limits_.max_speed_mps, "speed_mps", reason)) return false;
      return in_range(c.duration_s, 0.0, limits_.max_duration_s, "duration_s", reason);
    }
    case CommandKind::Arm:
    case CommandKind::Disarm:
    case CommandKind::Land:
    case CommandKind::StopTrajectory:
    case CommandKind::Kill:
      return true;
  }
  return false;
}

}  // namespace lfc::command
