// Conversions at the DDS boundary: stamps, poses, odometry frames, obstacles (with their
// checks), commands and acks, and the type registry's text/CSV output.
#include "lfc/dds/conversions.hpp"
#include "lfc/topic/type_registry.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace lfc::dds {
namespace {

TEST(Conversions, TimeRoundTripsIncludingNegativeNanoseconds) {
  for (const std::int64_t ns : {0LL, 1LL, 1'702'000'000'123'456'789LL, -1LL, -1'500'000'000LL}) {
    const auto t = to_time_msg(ns);
    EXPECT_LT(t.nanosec(), 1'000'000'000u);
    EXPECT_EQ(from_time_msg(t), ns);
  }
}

TEST(Conversions, MonotonicAndRealtimeMapBothWays) {
  const std::int64_t mono = 123'456'789'000LL;
  EXPECT_NEAR(static_cast<double>(realtime_to_mono_ns(mono_to_realtime_ns(mono)) - mono), 0.0, 1e5);
}

TEST(Conversions, PoseStampedKeepsTheHeaderStampAsCaptureStamp) {
  geometry_msgs::msg::PoseStamped m;
  to_msg(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5), 1'700'000'000'250'000'000LL, "world", m);
  const mocap::RawPose r = raw_pose_from_msg(m, 10, 20);
  EXPECT_EQ(r.capture_realtime_ns, 1'700'000'000'250'000'000LL);
  EXPECT_EQ(r.receive_mono_ns, 10);
  EXPECT_EQ(r.receive_realtime_ns, 20);
  EXPECT_EQ(r.pos_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.q.w(), 0.5);
  EXPECT_EQ(m.header().frame_id(), "world");
}

TEST(Conversions, OdometryTwistIsInTheBodyFrame) {
  StateOut s;
  s.stamp_ns = 1'000;
  s.pos_W_m = {1, 2, 3};
  s.q_WB = arrq(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));  // facing +y
  s.vel_W_mps = {0, 1, 0};  // forward
  s.omega_B_radps = {0, 0, 0.3};
  nav_msgs::msg::Odometry m;
  to_msg(s, "world", "base_link", m);
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_EQ(m.child_frame_id(), "base_link");
  EXPECT_NEAR(m.twist().twist().linear().x(), 1.0, 1e-12);
  EXPECT_NEAR(m.twist().twist().linear().y(), 0.0, 1e-12);
  EXPECT_EQ(m.twist().twist().angular().z(), 0.3);
  const StateOut back = state_from_msg(m);
  EXPECT_NEAR((eig(back.vel_W_mps) - eig(s.vel_W_mps)).norm(), 0.0, 1e-12);
  EXPECT_EQ(back.pos_W_m, s.pos_W_m);
}

lfc_msgs::msg::ObstacleArray one_obstacle() {
  ObstacleSet set;
  set.count = 1;
  set.stamp_ns = 5;
  auto& o = set.items[0];
  o.id = 3;
  o.pos_W_m = {1.75, 0, 1};
  o.radius_m = 0.35;
  o.height_m = 2.0;
  o.detection_radius_m = 0.75;
  o.zone_gain_mps = {0.5, 0.5, 0};
  o.zone_extent_m = {0.75, 0.75, 1};
  lfc_msgs::msg::ObstacleArray m;
  to_msg(set, "world", m);
  return m;
}

TEST(Conversions, ObstaclesRoundTripAndBadOnesAreNamed) {
  lfc_msgs::msg::ObstacleArray m = one_obstacle();
  ObstacleSet out;
  EXPECT_EQ(obstacles_from_msg(m, out), nullptr);
  ASSERT_EQ(out.count, 1u);
  EXPECT_EQ(out.items[0].id, 3u);
  EXPECT_EQ(out.items[0].detection_radius_m, 0.75);
  EXPECT_EQ(out.items[0].shape, ObstacleShape::Cylinder);

  m.obstacles()[0].radius_m(std::numeric_limits<double>::quiet_NaN());
  EXPECT_STREQ(obstacles_from_msg(m, out), "an obstacle's radius_m must be finite and > 0");
  m = one_obstacle();
  m.obstacles()[0].shape(9);
  EXPECT_STREQ(obstacles_from_msg(m, out), "an obstacle has an unknown shape (0 cylinder, 1 sphere)");
  m = one_obstacle();
  m.obstacles()[0].detection_radius_m(0.1);
  EXPECT_STREQ(obstacles_from_msg(m, out), "an obstacle's detection_radius_m must be finite and >= radius_m");
  EXPECT_EQ(out.count, 0u);
}

TEST(Conversions, CommandAndAckRoundTrip) {
  command::CommandRequest c;
  c.request_id = 77;
  c.client_id = 0xabcdef0123ULL;
  c.stamp_ns = 1'700'000'000'123'456'789;
  c.kind = command::CommandKind::StartTrajectory;
  c.raw_kind = 5;
  c.trajectory.assign("circle");
  c.target_W_m = {1, 2, 1.5};
  c.speed_mps = 0.7;
  lfc_msgs::msg::Command m;
  to_msg(c, m);
  const command::CommandRequest back = command_from_msg(m, 99);
  EXPECT_EQ(back.request_id, 77u);
  EXPECT_EQ(back.client_id, 0xabcdef0123ULL);
  EXPECT_EQ(back.stamp_ns, 1'700'000'000'123'456'789);
  EXPECT_EQ(back.kind, command::CommandKind::StartTrajectory);
  EXPECT_EQ(back.trajectory.view(), "circle");
  EXPECT_EQ(back.target_W_m, c.target_W_m);
  EXPECT_EQ(back.receive_stamp_ns, 99);
  m.kind(200);
  EXPECT_EQ(command_from_msg(m, 0).kind, command::CommandKind::Unknown);
  EXPECT_EQ(command_from_msg(m, 0).raw_kind, 200);

  command::CommandAck a;
  a.request_id = 77;
  a.client_id = 0xabcdef0123ULL;
  a.raw_kind = 5;
  a.reason.assign("not armed");
  lfc_msgs::msg::CommandAck am;
  to_msg(a, am);
  const command::CommandAck ab = ack_from_msg(am);
  EXPECT_EQ(ab.request_id, 77u);
  EXPECT_EQ(ab.client_id, 0xabcdef0123ULL);
  EXPECT_FALSE(ab.accepted);
  EXPECT_EQ(ab.reason.view(), "not armed");
  EXPECT_EQ(command::command_kind_from_string("takeoff"), command::CommandKind::Takeoff);
  EXPECT_EQ(command::command_kind_from_string("fly"), command::CommandKind::Unknown);
}

TEST(TypeRegistry, JsonUsesIdlFieldNamesAndNullForNan) {
  const TypeInfo* t = find_type_by_ros_name("geometry_msgs/msg/PoseStamped");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->dds_name, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(find_type_by_ros_name("geometry_msgs/PoseStamped"), t);
  geometry_msgs::msg::PoseStamped m;
  m.header().stamp().sec(12);
  m.header().frame_id("wor\"ld");
  m.pose().position().x(std::numeric_limits<double>::quiet_NaN());
  m.pose().orientation().w(1.0);
  EXPECT_EQ(t->to_text(&m, TextStyle::Json),
            R"({"header":{"stamp":{"sec":12,"nanosec":0},"frame_id":"wor\"ld"},"pose":{"position":{"x":null,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  EXPECT_EQ(t->to_text(&m, TextStyle::Plain),
            R"({header: {stamp: {sec: 12, nanosec: 0}, frame_id: "wor\"ld"}, pose: {position: {x: nan, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}})");
}

TEST(TypeRegistry, FlattensSequencesAndArraysWithIndexedColumns) {
  const TypeInfo* t = find_type_by_ros_name("nav_msgs/msg/Odometry");
  ASSERT_NE(t, nullptr);
  OwnedSample s(*t);
  t->fill_example(s.get(), 1);
  std::vector<std::pair<std::string, std::string>> kv;
  t->flatten(s.get(), kv);
  ASSERT_EQ(kv.size(), 4u + 7u + 36u + 6u + 36u);
  EXPECT_EQ(kv[0].first, "header.stamp.sec");
  EXPECT_EQ(kv[3].first, "child_frame_id");
  EXPECT_EQ(kv[4].first, "pose.pose.position.x");
  EXPECT_EQ(kv[11].first, "pose.covariance.0");
  EXPECT_EQ(kv.back().first, "twist.covariance.35");

  const TypeInfo* h = find_type_by_ros_name("lfc_msgs/msg/Health");
  OwnedSample hs(*h);
  h->fill_example(hs.get(), 2);
  kv.clear();
  h->flatten(hs.get(), kv);
  EXPECT_EQ(kv[3].first, "threads.0.name");
  bool has_second_esc = false;
  for (const auto& [k, v] : kv) has_second_esc = has_second_esc || k == "escs.1.rpm";
  EXPECT_TRUE(has_second_esc);
}

TEST(TypeRegistry, EveryTypeHasItsIdlSchemaWithDependencies) {
  EXPECT_EQ(all_types().size(), 24u);  // lfc_msgs/msg/FleetCommand the 24th (issue 18)
  for (const auto& t : all_types()) {
    const std::string schema = ros2idl_schema(t);
    const std::string shortname = t.ros_name.substr(t.ros_name.rfind('/') + 1);
    EXPECT_NE(schema.find("struct " + shortname + " {"), std::string::npos) << t.ros_name;
    EXPECT_EQ(schema.find("#include"), std::string::npos) << t.ros_name;
  }
  const std::string odom = ros2idl_schema(*find_type_by_ros_name("nav_msgs/msg/Odometry"));
  EXPECT_EQ(odom.rfind(std::string(80, '=') + "\nIDL: nav_msgs/msg/Odometry\n", 0), 0u) << "the root's delimiter first";
  for (const char* dep : {"IDL: std_msgs/msg/Header\n", "IDL: builtin_interfaces/msg/Time\n", "IDL: geometry_msgs/msg/Twist\n",
                          "IDL: geometry_msgs/msg/Vector3\n", "IDL: geometry_msgs/msg/Quaternion\n"}) {
    EXPECT_NE(odom.find(dep), std::string::npos) << dep;
  }
  const std::string fleet = ros2idl_schema(*find_type_by_ros_name("lfc_msgs/msg/FleetCommand"));
  EXPECT_NE(fleet.find("IDL: lfc_msgs/msg/Command\n"), std::string::npos) << "its nested Command's definition";
  EXPECT_NE(fleet.find("sequence<string<32>, 16> vehicles;"), std::string::npos);
}

TEST(TypeRegistry, CdrRoundTripOfEveryTypeAndTruncationIsRefused) {
  for (const auto& t : all_types()) {
    OwnedSample a(t);
    OwnedSample b(t);
    t.fill_example(a.get(), 3);
    std::vector<std::uint8_t> bytes;
    ASSERT_TRUE(a.serialize(bytes)) << t.ros_name;
    ASSERT_TRUE(b.deserialize(bytes.data(), bytes.size())) << t.ros_name;
    EXPECT_EQ(a.text(TextStyle::Json), b.text(TextStyle::Json)) << t.ros_name;
    if (bytes.size() > 8) {
      EXPECT_FALSE(b.deserialize(bytes.data(), bytes.size() / 2)) << t.ros_name;
    }
  }
}

}  // namespace
}  // namespace lfc::dds
