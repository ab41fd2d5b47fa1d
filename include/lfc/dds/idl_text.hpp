#pragma once
// The IDL text of every message type this project builds, compiled in (generated from idl/ at
// configure time into lfc::msg_idl), so recordings and onboard logs embed their schemas without
// finding idl/ at run time. lfc::msg_idl links no DDS: lfcd's logger and the tools share it.
// Not RT-safe: the first call builds a static table; the schema text allocates.

#include <string>
#include <string_view>
#include <vector>

namespace lfc::dds {

struct IdlFile {
  std::string path;  // relative to idl/, e.g. "geometry_msgs/msg/PoseStamped.idl"
  std::string text;  // the file as written
};

/// Every IDL file, in dependency order (a file's includes come before it).
const std::vector<IdlFile>& idl_files();

/// The "ros2idl" schema of a type ("nav_msgs/msg/Odometry"): its IDL, then each dependency's,
/// each behind rosbag2's "====" / "IDL: pkg/msg/T" delimiter (lfc/mcap/ros2.hpp), #include
/// lines dropped (every dependency is in the text). Empty for a type with no IDL here.
std::string ros2idl_schema(std::string_view ros_type);

}  // namespace lfc::dds
