#pragma once
// Every message type this project knows, type-erased for tools (lfc-topic, recording, tests):
// DDS and ROS names, a TopicDataType factory, text/JSON output with the IDL's field names, CSV
// flattening, a deterministic example sample, and the IDL schema text for MCAP.
// Also the table of the daemon's topics (name, type, QoS class, direction, frame).
//
// Not RT-safe (allocates): for tools and for the daemon's start-up only.

#include "lfc/dds/config.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/idl_text.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lfc::dds {

enum class TextStyle : std::uint8_t {
  Json,   // {"header":{"stamp":{"sec":1,...}}}: keys exactly as the IDL fields; NaN/inf as null
  Plain,  // header: {stamp: {sec: 1, ...}}: one line for humans
};

struct TypeInfo {
  std::string ros_name;  // "geometry_msgs/msg/PoseStamped"
  std::string dds_name;  // "geometry_msgs::msg::dds_::PoseStamped_"
  std::string idl_path;  // "geometry_msgs/msg/PoseStamped.idl"
  std::function<fdds::TopicDataType*()> make_type;
  std::function<std::string(const void*, TextStyle)> to_text;
  /// (column, value) pairs: "pose.position.x", arrays as "covariance.0".
  std::function<void(const void*, std::vector<std::pair<std::string, std::string>>&)> flatten;
  /// A deterministic sample derived from `seed` (every field set, sequences of 2).
  std::function<void(void*, std::uint32_t seed)> fill_example;
};

/// All types, ROS name order.
const std::vector<TypeInfo>& all_types();
const TypeInfo* find_type_by_dds_name(std::string_view dds_name);
/// Accepts "geometry_msgs/msg/PoseStamped" or "geometry_msgs/PoseStamped".
const TypeInfo* find_type_by_ros_name(std::string_view ros_name);

/// The type's "ros2idl" schema for MCAP (lfc/dds/idl_text.hpp: ros2idl_schema of its ROS name).
std::string ros2idl_schema(const TypeInfo& t);

/// A sample of any registered type, owned (created/deleted through its TopicDataType).
class OwnedSample {
 public:
  explicit OwnedSample(const TypeInfo& t);
  ~OwnedSample();
  OwnedSample(const OwnedSample&) = delete;
  OwnedSample& operator=(const OwnedSample&) = delete;
  OwnedSample(OwnedSample&&) = delete;
  OwnedSample& operator=(OwnedSample&&) = delete;
  [[nodiscard]] void* get() const noexcept { return data_; }
  [[nodiscard]] fdds::TopicDataType& type() const noexcept { return *type_; }
  /// CDR bytes (with the 4-byte encapsulation header) of the sample. False on failure.
  bool serialize(std::vector<std::uint8_t>& out) const;
  /// Decodes CDR bytes (with encapsulation header) into the sample. False when malformed.
  bool deserialize(const std::uint8_t* data, std::size_t size);
  [[nodiscard]] std::string text(TextStyle s) const { return info_.to_text(data_, s); }

 private:
  const TypeInfo& info_;
  std::unique_ptr<fdds::TopicDataType> type_;
  void* data_;
};

enum class Direction : std::uint8_t { In, Out };

struct TopicSpec {
  std::string name;      // "rt/lfc/odom"
  std::string ros_type;  // "nav_msgs/msg/Odometry"
  QosClass qos;
  Direction direction;   // seen from the daemon
  std::string frame;     // frames of the payload
  std::string purpose;
};

/// The daemon's topics under the configured names.
std::vector<TopicSpec> daemon_topics(const TopicNames& names);

}  // namespace lfc::dds
