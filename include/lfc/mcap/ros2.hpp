#pragma once
// The MCAP "ros2" profile as rosbag2 writes it (rosbag2_storage_mcap), so that recordings and
// onboard logs open in `ros2 bag`, Foxglove and anything reading rosbag2's files:
//   - channel topics are ROS names ("/lfc/odom"), not the DDS names they travel under
//     ("rt/lfc/odom"); the DDS name is kept in the channel metadata under "dds_topic";
//   - every channel carries "offered_qos_profiles": the QoS of the topic's writers, as the YAML
//     list rosbag2 writes (Humble's integer enums, infinite durations as 2^63-1 s);
//   - schemas are "ros2idl": every definition, the root's included, preceded by a line of 80
//     '=' and "IDL: pkg/msg/Type" (rosbag2's message_definition_encoding.md, MCAP's appendix);
//   - message encoding "cdr".
// Pure text functions: no I/O, allocate. Not RT-safe.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lfc::mcap {

/// "rt/lfc/odom" -> "/lfc/odom". A DDS name outside ROS's "rt/" namespace is returned as it
/// is (it has no ROS name).
std::string ros_topic_name(std::string_view dds_topic);

/// One writer's QoS as rosbag2 records it.
struct OfferedQos {
  bool reliable = true;
  bool transient_local = false;
  /// KEEP_LAST depth; 0: the history is not known (rosbag2 writes history 3 "unknown", depth 0,
  /// for what it learnt through discovery, which does not carry the history).
  std::uint32_t keep_last_depth = 0;
};

/// The "offered_qos_profiles" YAML: one list item per writer (an empty list, "[]", for none).
std::string offered_qos_profiles_yaml(const std::vector<OfferedQos>& writers);

/// A ros2-profile channel's metadata: offered_qos_profiles and dds_topic.
std::map<std::string, std::string> ros2_channel_metadata(std::string_view dds_topic,
                                                         const std::vector<OfferedQos>& writers);

/// One IDL definition: its type name ("geometry_msgs/msg/Pose") and text.
struct IdlDefinition {
  std::string type;
  std::string text;
};

/// The ros2idl schema text: the root type first, then its dependencies, each behind its
/// "====...\nIDL: type\n" delimiter.
std::string ros2idl_schema_text(const std::vector<IdlDefinition>& root_first);

}  // namespace lfc::mcap
