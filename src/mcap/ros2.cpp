#include "lfc/mcap/ros2.hpp"

namespace lfc::mcap {

std::string ros_topic_name(std::string_view dds_topic) {
  constexpr std::string_view kRosTopics = "rt/";
  if (dds_topic.substr(0, kRosTopics.size()) != kRosTopics) return std::string(dds_topic);
  // Appended, not `"/" + std::string(...)`: GCC 12 at -O3 reports a false -Wrestrict on that
  // operator+ (GCC bug 105329).
  std::string ros("/");
  ros.append(dds_topic.substr(kRosTopics.size()));
  return ros;
}

std::string offered_qos_profiles_yaml(const std::vector<OfferedQos>& writers) {
  if (writers.empty()) return "[]";
  // rmw's enums as Humble's rosbag2 writes them: history 1 keep_last / 3 unknown; reliability
  // 1 reliable / 2 best_effort; durability 1 transient_local / 2 volatile; liveliness 1 automatic.
  constexpr const char* kInfinite = "\n    sec: 9223372036854775807\n    nsec: 4294967295";
  std::string y;
  for (std::size_t i = 0; i < writers.size(); ++i) {
    const OfferedQos& q = writers[i];
    if (i > 0) y += '\n';
    y += "- history: ";
    y += q.keep_last_depth > 0 ? "1" : "3";
    y += "\n  depth: " + std::to_string(q.keep_last_depth);
    y += "\n  reliability: ";
    y += q.reliable ? "1" : "2";
    y += "\n  durability: ";
    y += q.transient_local ? "1" : "2";
    y += std::string("\n  deadline:") + kInfinite;
    y += std::string("\n  lifespan:") + kInfinite;
    y += "\n  liveliness: 1";
    y += std::string("\n  liveliness_lease_duration:") + kInfinite;
    y += "\n  avoid_ros_namespace_conventions: false";
  }
  return y;
}

std::map<std::string, std::string> ros2_channel_metadata(std::string_view dds_topic,
                                                         const std::vector<OfferedQos>& writers) {
  return {{"offered_qos_profiles", offered_qos_profiles_yaml(writers)}, {"dds_topic", std::string(dds_topic)}};
}

std::string ros2idl_schema_text(const std::vector<IdlDefinition>& root_first) {
  std::string out;
  for (const IdlDefinition& d : root_first) {
    out += "================================================================================\nIDL: ";
    out += d.type;
    out += '\n';
    out += d.text;
    if (!d.text.empty() && d.text.back() != '\n') out += '\n';
  }
  return out;
}

}  // namespace lfc::mcap
