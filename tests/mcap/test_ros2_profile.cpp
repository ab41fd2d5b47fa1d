// The ros2 profile's text, golden: ROS names for DDS names, rosbag2's offered_qos_profiles YAML,
// and the ros2idl layout with a delimiter before every definition, the root's included.
#include "lfc/mcap/ros2.hpp"

#include <gtest/gtest.h>

namespace lfc::mcap {
namespace {

TEST(Ros2Profile, DdsTopicsUnderRtAreRecordedUnderTheirRosNames) {
  EXPECT_EQ(ros_topic_name("rt/lfc/odom"), "/lfc/odom");
  EXPECT_EQ(ros_topic_name("rt/vrpn_mocap/lfc1/pose"), "/vrpn_mocap/lfc1/pose");
  EXPECT_EQ(ros_topic_name("ros_discovery_info"), "ros_discovery_info") << "not a ROS topic: kept as it is";
}

TEST(Ros2Profile, OfferedQosProfilesAreRosbag2sYaml) {
  const std::string reliable_transient_local =
      "- history: 3\n"
      "  depth: 0\n"
      "  reliability: 1\n"
      "  durability: 1\n"
      "  deadline:\n"
      "    sec: 9223372036854775807\n"
      "    nsec: 4294967295\n"
      "  lifespan:\n"
      "    sec: 9223372036854775807\n"
      "    nsec: 4294967295\n"
      "  liveliness: 1\n"
      "  liveliness_lease_duration:\n"
      "    sec: 9223372036854775807\n"
      "    nsec: 4294967295\n"
      "  avoid_ros_namespace_conventions: false";
  EXPECT_EQ(offered_qos_profiles_yaml({{true, true, 0}}), reliable_transient_local);
  const std::string two = offered_qos_profiles_yaml({{true, true, 0}, {false, false, 10}});
  EXPECT_EQ(two.rfind(reliable_transient_local + "\n- history: 1\n  depth: 10\n  reliability: 2\n  durability: 2\n", 0), 0u)
      << two;
  EXPECT_EQ(offered_qos_profiles_yaml({}), "[]");
  const auto meta = ros2_channel_metadata("rt/lfc/mode", {{true, true, 0}});
  EXPECT_EQ(meta.at("dds_topic"), "rt/lfc/mode");
  EXPECT_EQ(meta.at("offered_qos_profiles"), reliable_transient_local);
}

TEST(Ros2Profile, Ros2idlPutsADelimiterBeforeEveryDefinitionRootIncluded) {
  const std::string d(80, '=');
  EXPECT_EQ(ros2idl_schema_text({{"pkg/msg/A", "module pkg { struct A { pkg::msg::B b; }; };\n"},
                                 {"pkg/msg/B", "module pkg { struct B { double x; }; };"}}),
            d + "\nIDL: pkg/msg/A\nmodule pkg { struct A { pkg::msg::B b; }; };\n" +
            d + "\nIDL: pkg/msg/B\nmodule pkg { struct B { double x; }; };\n");
}

}  // namespace
}  // namespace lfc::mcap
