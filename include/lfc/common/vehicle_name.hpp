#pragma once
// A fleet vehicle's name and the ROS 2 namespace its topics live under. Shared by lfcd (its
// `fleet:` section and its neighbours' odometry topics) and lfc-topic (--config with a fleet
// vehicle's file), so a tool and the daemon can never disagree on a topic name.

#include <algorithm>
#include <cctype>
#include <string>

namespace lfc {

/// The rule valid_vehicle_name checks, for error messages.
inline constexpr const char* kVehicleNameRule = "a letter, then letters, digits or _, at most 31";

/// Whether `name` may name a fleet vehicle: a ROS 2 namespace token (a letter, then letters,
/// digits or '_'), at most 31 characters.
[[nodiscard]] inline bool valid_vehicle_name(const std::string& name) noexcept {
  if (name.empty() || name.size() > 31) return false;
  if (std::isalpha(static_cast<unsigned char>(name[0])) == 0) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_'; });
}

/// A vehicle's topic prefix: rt/<name>/lfc ("" -> rt/lfc, the single vehicle's).
[[nodiscard]] inline std::string vehicle_topic_prefix(const std::string& name) {
  return name.empty() ? std::string("rt/lfc") : "rt/" + name + "/lfc";
}

}  // namespace lfc
