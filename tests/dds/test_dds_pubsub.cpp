// Every message type crosses Fast DDS in-process and between processes (lfc-topic pub in a
// child process); the QoS profiles carry the documented policies; the flight mode reaches a late
// joiner; commands are validated and acknowledged; a QoS incompatibility is detected by name.
#include "lfc/common/clock.hpp"
#include "lfc/dds/command_subscriber.hpp"
#include "lfc/dds/conversions.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/obstacle_input.hpp"
#include "lfc/dds/telemetry_publisher.hpp"
#include "lfc/topic/type_registry.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>

namespace lfc::dds {
namespace {

using test::Child;
using test::test_domain;

std::string topic_for(const TypeInfo& t) {
  std::string s = "rt/lfc_test/" + t.ros_name;
  return s;
}

bool take_within(ReaderBase& r, OwnedSample& s, int timeout_ms) {
  fdds::SampleInfo info;
  for (int i = 0; i < timeout_ms / 5; ++i) {
    if (r.take_untyped(s.get(), info)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(QosProfiles, CarryTheDocumentedPolicies) {
  Participant p(test_domain(), default_qos_file());
  const auto stream = p.reader_qos(QosClass::Stream);
  EXPECT_EQ(stream.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(stream.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(stream.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(stream.history().depth, 1);
  const auto sw = p.writer_qos(QosClass::Stream);
  EXPECT_EQ(sw.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sw.history().depth, 1);
  const auto state = p.writer_qos(QosClass::State);
  EXPECT_EQ(state.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(state.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(p.reader_qos(QosClass::State).durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  const auto cmd = p.reader_qos(QosClass::Command);
  EXPECT_EQ(cmd.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(cmd.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(cmd.history().depth, 16);
  const auto cmd_w = p.writer_qos(QosClass::Command);
  EXPECT_EQ(cmd_w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(cmd_w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

TEST(Participant, MissingProfileFileIsNamed) {
  try {
    Participant p(test_domain(), "/nonexistent/lfc_qos.xml");
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.what(), "QoS profile file /nonexistent/lfc_qos.xml: no such file");
  }
}

TEST(Participant, TopicReusedWithAnotherTypeIsRefused) {
  Participant p(test_domain(), default_qos_file());
  const TypeInfo* a = find_type_by_ros_name("geometry_msgs/msg/Point");
  const TypeInfo* b = find_type_by_ros_name("geometry_msgs/msg/Vector3");
  WriterBase w(p, "rt/lfc_test/clash", a->make_type(), QosClass::Stream);
  try {
    WriterBase w2(p, "rt/lfc_test/clash", b->make_type(), QosClass::Stream);
    FAIL() << "expected DdsError";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("topic rt/lfc_test/clash is already used with type geometry_msgs::msg::dds_::Point_"),
              std::string::npos)
        << e.what();
  }
}

TEST(PubSub, EveryTypeRoundTripsInProcess) {
  Participant p(test_domain(), default_qos_file());
  std::uint32_t seed = 1;
  for (const auto& t : all_types()) {
    SCOPED_TRACE(t.ros_name);
    ReaderBase r(p, topic_for(t), t.make_type(), QosClass::Command);
    WriterBase w(p, topic_for(t), t.make_type(), QosClass::Command);
    ASSERT_TRUE(w.wait_for_readers(1, 5000));
    OwnedSample out(t);
    t.fill_example(out.get(), seed);
    ASSERT_TRUE(w.write_untyped(out.get()));
    OwnedSample in(t);
    ASSERT_TRUE(take_within(r, in, 5000));
    EXPECT_EQ(in.text(TextStyle::Json), out.text(TextStyle::Json));
    ++seed;
  }
}

TEST(PubSub, EveryTypeRoundTripsBetweenProcesses) {
  // Four lfc-topic processes at a time: a slow or loaded machine discovers a handful of
  // participants quickly, two dozen at once slowly.
  const int domain = test_domain();
  Participant p(domain, default_qos_file());
  const auto& types = all_types();
  constexpr std::size_t kBatch = 4;
  for (std::size_t first = 0; first < types.size(); first += kBatch) {
    const std::size_t last = std::min(types.size(), first + kBatch);
    std::vector<std::unique_ptr<ReaderBase>> readers;
    std::vector<std::unique_ptr<Child>> children;
    for (std::size_t k = first; k < last; ++k) {
      const TypeInfo& t = types[k];
      readers.push_back(std::make_unique<ReaderBase>(p, topic_for(t), t.make_type(), QosClass::Command));
      children.push_back(std::make_unique<Child>(std::vector<std::string>{
          LFC_TOPIC_BIN, "--domain", std::to_string(domain), "pub", topic_for(t), "--type", t.ros_name, "--example",
          "--seed", std::to_string(11 + k), "--qos-class", "command", "--wait-subscribers", "1", "--rate", "20",
          "--count", "1200", "--timeout", "60"}));
    }
    for (std::size_t k = first; k < last; ++k) {
      const TypeInfo& t = types[k];
      SCOPED_TRACE(t.ros_name);
      OwnedSample in(t);
      ASSERT_TRUE(take_within(*readers[k - first], in, 60000)) << "no sample from the lfc-topic process";
      OwnedSample expected(t);
      t.fill_example(expected.get(), static_cast<std::uint32_t>(11 + k));
      EXPECT_EQ(in.text(TextStyle::Json), expected.text(TextStyle::Json));
    }
  }
}

TEST(Telemetry, FlightModeReachesALateJoinerAndStreamsArePublished) {
  const int domain = test_domain();
  Participant p(domain, default_qos_file());
  DdsConfig cfg = DdsConfig::defaults();
  cfg.topics = TopicNames::with_prefix("rt/lfc_test");
  TelemetryPublisher tp(p, cfg);
  FlightModeOut m;
  m.stamp_ns = lfc::mono_now_ns();
  m.mode = FlightModeKind::Hover;
  m.reason.assign("takeoff complete");
  ASSERT_TRUE(tp.publish(m));
  // A reader created after the write, in another participant, still gets it (transient local).
  Participant late(domain, default_qos_file());
  Reader<lfc_msgs::msg::FlightModePubSubType> r(late, cfg.topics.mode, QosClass::State);
  lfc_msgs::msg::FlightMode got;
  fdds::SampleInfo info;
  bool ok = false;
  for (int i = 0; i < 1000 && !ok; ++i) {
    ok = r.take(got, info);
    if (!ok) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.mode(), 3);
  EXPECT_STREQ(got.name().c_str(), "HOVER");
  EXPECT_STREQ(got.reason().c_str(), "takeoff complete");

  Reader<nav_msgs::msg::OdometryPubSubType> odom(late, cfg.topics.odom, QosClass::Stream);
  StateOut s;
  s.stamp_ns = lfc::mono_now_ns();
  s.pos_W_m = {1, 2, 3};
  nav_msgs::msg::Odometry o;
  ok = false;
  for (int i = 0; i < 1000 && !ok; ++i) {
    tp.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ok = odom.take(o, info);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(o.pose().pose().position().z(), 3.0);
  EXPECT_EQ(o.header().frame_id(), "world");
  EXPECT_EQ(o.child_frame_id(), "base_link");
}

/// A CommandSubscriber (the daemon's side) and a client writer/ack reader in another participant.
struct CommandLink : ::testing::Test {
  const int domain = test_domain();
  const TopicNames topics = TopicNames::with_prefix("rt/lfc_test/cmd");
  Participant daemon{domain, default_qos_file()};
  CommandSubscriber sub{daemon, topics, command::CommandLimits{}};
  Participant client{domain, default_qos_file()};
  Writer<lfc_msgs::msg::CommandPubSubType> w{client, topics.command, QosClass::Command};
  Reader<lfc_msgs::msg::CommandAckPubSubType> acks{client, topics.command_ack, QosClass::Command};

  // Every end of both links matched before the first write. Matching is one-sided in DDS: the
  // client's ack reader can have matched the daemon's ack writer while that writer has not yet
  // matched the reader, and an ack written then never reaches the (volatile) reader. Waiting for
  // the reader's side only is what made loaded runs lose every ack.
  void SetUp() override {
    ASSERT_TRUE(w.wait_for_readers(1, 5000));
    ASSERT_TRUE(test::wait_until([&] {
      return acks.status().matched.load() == 1 && sub.matched_ack_readers() == 1 && sub.matched_command_writers() == 1;
    }, 10000)) << "matched: client ack reader " << acks.status().matched.load() << ", daemon ack writer "
               << sub.matched_ack_readers() << ", daemon command reader " << sub.matched_command_writers();
  }
  static lfc_msgs::msg::Command command(std::uint32_t id, std::uint8_t kind) {
    lfc_msgs::msg::Command c;
    c.request_id(id);
    c.client_id(0x1f);
    c.stamp(to_time_msg(lfc::realtime_now_ns()));  // inside the replay guard's stamp window
    c.kind(kind);
    return c;
  }
  bool poll_within(command::CommandRequest& req, int timeout_ms) {
    for (int i = 0; i < timeout_ms / 5; ++i) {
      if (sub.poll(req)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  /// Acks received within timeout_ms, until `n` have arrived.
  std::vector<lfc_msgs::msg::CommandAck> acks_within(std::size_t n, int timeout_ms) {
    std::vector<lfc_msgs::msg::CommandAck> out;
    lfc_msgs::msg::CommandAck a;
    fdds::SampleInfo info;
    for (int i = 0; i < timeout_ms / 5 && out.size() < n; ++i) {
      while (acks.take(a, info)) out.push_back(a);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return out;
  }
};

TEST_F(CommandLink, InvalidCommandsAreRejectedWithAReasonAndValidOnesReachTheCaller) {
  lfc_msgs::msg::Command bad = command(1, 3);  // takeoff to NaN
  bad.altitude_m(std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(w.write(bad));
  ASSERT_TRUE(w.write(command(2, 99)));
  ASSERT_TRUE(w.write(command(3, 1)));  // arm
  command::CommandRequest req;
  ASSERT_TRUE(poll_within(req, 5000));
  EXPECT_EQ(req.request_id, 3u);
  EXPECT_EQ(req.kind, command::CommandKind::Arm);
  EXPECT_EQ(sub.rejected(), 2u);
  ASSERT_TRUE(sub.ack(req, true, ""));
  std::map<std::uint32_t, lfc_msgs::msg::CommandAck> by_id;
  for (const auto& a : acks_within(3, 5000)) by_id[a.request_id()] = a;
  ASSERT_EQ(by_id.size(), 3u);
  EXPECT_FALSE(by_id[1].accepted());
  EXPECT_STREQ(by_id[1].reason().c_str(), "altitude_m nan is outside [0.2, 3]");
  EXPECT_FALSE(by_id[2].accepted());
  EXPECT_EQ(by_id[2].kind(), 99);
  EXPECT_STREQ(by_id[2].reason().c_str(), "unknown command kind 99 (known: 1 arm .. 7 kill)");
  EXPECT_TRUE(by_id[3].accepted());
  EXPECT_STREQ(by_id[3].reason().c_str(), "");
}

TEST_F(CommandLink, ARepeatedRequestIsPassedOnOnceAndItsAckResent) {
  ASSERT_TRUE(w.write(command(9, 4)));  // land
  command::CommandRequest req;
  ASSERT_TRUE(poll_within(req, 5000));
  ASSERT_TRUE(sub.ack(req, true, ""));
  ASSERT_TRUE(w.write(command(9, 4)));  // the sender did not see the ack in time and repeats
  EXPECT_FALSE(poll_within(req, 500)) << "a repeat must not reach the state machine again";
  EXPECT_EQ(sub.duplicates(), 1u);
  const auto got = acks_within(2, 5000);
  ASSERT_EQ(got.size(), 2u);
  for (const auto& a : got) {
    EXPECT_EQ(a.request_id(), 9u);
    EXPECT_TRUE(a.accepted());
  }
}

TEST_F(CommandLink, AReplayFromAnotherWriterAndAStaleStampAreRejectedWithTheReasonInTheAck) {
  // GIVEN client 0x1f's command 20 accepted
  ASSERT_TRUE(w.write(command(20, 4)));
  command::CommandRequest req;
  ASSERT_TRUE(poll_within(req, 5000));
  ASSERT_TRUE(sub.ack(req, true, ""));
  // WHEN a recording of it is played back by another writer, and a new command is stamped 10 s ago
  Writer<lfc_msgs::msg::CommandPubSubType> replayer(client, topics.command, QosClass::Command);
  ASSERT_TRUE(test::wait_until([&] { return sub.matched_command_writers() == 2; }, 10000));
  ASSERT_TRUE(replayer.wait_for_readers(1, 5000));
  ASSERT_TRUE(replayer.write(command(20, 4)));
  lfc_msgs::msg::Command stale = command(21, 4);
  stale.stamp(to_time_msg(lfc::realtime_now_ns() - 10'000'000'000));
  ASSERT_TRUE(w.write(stale));
  // THEN neither reaches the state machine, and each is answered with why
  EXPECT_FALSE(poll_within(req, 1000));
  EXPECT_EQ(sub.replays_refused(), 2u);
  std::map<std::pair<std::uint32_t, bool>, std::string> got;
  for (const auto& a : acks_within(3, 5000)) got[{a.request_id(), a.accepted()}] = a.reason().to_string();
  ASSERT_EQ(got.size(), 3u);
  const std::string replayed = got[{20u, false}];
  const std::string stale_reason = got[{21u, false}];
  EXPECT_EQ(replayed, "replayed or old request_id 20 from client 000000000000001f (last accepted 20)");
  EXPECT_EQ(stale_reason.rfind("stamp 10.", 0), 0u) << stale_reason;
  EXPECT_NE(stale_reason.find("behind this vehicle's clock, outside the 5000 ms window"), std::string::npos);
  EXPECT_EQ(sub.last_rejection().request_id, 21u);
  EXPECT_EQ(sub.last_rejection().client_id, 0x1fu);
}

TEST(Obstacles, ArrayAndMocapBodiesMergeAndBadArraysAreRejectedByName) {
  const int domain = test_domain();
  Participant p(domain, default_qos_file());
  const auto yaml = lfc::config::Section::load_string(
      "bodies:\n  - {topic: rt/lfc_test/pole/pose, id: 101, shape: cylinder, radius_m: 0.35, height_m: 2,\n"
      "     detection_radius_m: 0.75, zone_gain_mps: [0.5, 0.5, 0], zone_extent_m: [0.75, 0.75, 1]}\n",
      "obstacles.yaml");
  ObstacleInput input(p, "rt/lfc_test/obstacles", obstacle_input_config_from_section(yaml), mocap::MocapConfig{});
  Participant other(domain, default_qos_file());
  Writer<lfc_msgs::msg::ObstacleArrayPubSubType> arrays(other, "rt/lfc_test/obstacles", QosClass::Stream);
  Writer<geometry_msgs::msg::PoseStampedPubSubType> pole(other, "rt/lfc_test/pole/pose", QosClass::Stream);
  // Both ends of both links matched before the single write of each: a best-effort sample that
  // reaches a reader before the reader has matched its writer is dropped (what lost both
  // obstacles on loaded runs when only the writers' side was awaited).
  ASSERT_TRUE(arrays.wait_for_readers(1, 5000));
  ASSERT_TRUE(pole.wait_for_readers(1, 5000));
  ASSERT_TRUE(test::wait_until([&] { return input.matched_array_writers() == 1 && input.matched_body_writers(0) == 1; },
                               10000))
      << "matched: array reader " << input.matched_array_writers() << ", body reader " << input.matched_body_writers(0);
  ObstacleSet set;
  set.count = 1;
  set.stamp_ns = lfc::mono_now_ns();
  set.items[0].id = 7;
  set.items[0].shape = ObstacleShape::Sphere;
  set.items[0].radius_m = 0.2;
  set.items[0].detection_radius_m = 0.5;
  set.items[0].zone_extent_m = {0.5, 0.5, 0.5};
  lfc_msgs::msg::ObstacleArray am;
  to_msg(set, "world", am);
  ASSERT_TRUE(arrays.write(am));
  geometry_msgs::msg::PoseStamped pm;
  to_msg(Eigen::Vector3d(1.75, 0, 1), Eigen::Quaterniond::Identity(), lfc::realtime_now_ns(), "world", pm);
  ASSERT_TRUE(pole.write(pm));
  ObstacleSet out;
  for (int i = 0; i < 1000 && out.count < 2; ++i) {
    input.poll(out, lfc::mono_now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(out.count, 2u);
  EXPECT_EQ(out.items[0].id, 7u);
  EXPECT_EQ(out.items[0].shape, ObstacleShape::Sphere);
  EXPECT_EQ(out.items[1].id, 101u);
  EXPECT_EQ(lfc::eig(out.items[1].pos_W_m), Eigen::Vector3d(1.75, 0, 1));
  EXPECT_EQ(out.items[1].detection_radius_m, 0.75);
  // A body not seen for longer than max_age_ms drops out.
  input.poll(out, lfc::mono_now_ns() + 2'000'000'000LL);
  EXPECT_EQ(out.count, 1u);

  am.obstacles()[0].radius_m(-1.0);
  ASSERT_TRUE(arrays.write(am));
  for (int i = 0; i < 1000 && input.rejected_arrays() == 0; ++i) {
    input.poll(out, lfc::mono_now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(input.rejected_arrays(), 1u);
  EXPECT_STREQ(input.last_error(), "an obstacle's radius_m must be finite and > 0");
  EXPECT_EQ(out.items[0].radius_m, 0.2) << "the previous array stays";
}

TEST(Obstacles, SourceBodiesReadsTheBodiesOnlyAndDropsAStaleOne) {
  const int domain = test_domain();
  Participant p(domain, default_qos_file());
  const auto yaml = lfc::config::Section::load_string(
      "source: bodies\nbody_timeout_ms: 200\n"
      "bodies:\n  - {topic: rt/lfc_test/box/pose, id: 7, shape: sphere, radius_m: 0.2,\n"
      "     detection_radius_m: 0.6, zone_gain_mps: [6, 6, 1], zone_extent_m: [0.18, 0.18, 0.18]}\n",
      "obstacles.yaml");
  ObstacleInput input(p, "rt/lfc_test/obstacles2", obstacle_input_config_from_section(yaml), mocap::MocapConfig{});
  Participant other(domain, default_qos_file());
  Writer<lfc_msgs::msg::ObstacleArrayPubSubType> arrays(other, "rt/lfc_test/obstacles2", QosClass::Stream);
  Writer<geometry_msgs::msg::PoseStampedPubSubType> box(other, "rt/lfc_test/box/pose", QosClass::Stream);
  ASSERT_TRUE(box.wait_for_readers(1, 5000));
  ASSERT_TRUE(test::wait_until([&] { return input.matched_body_writers(0) == 1; }, 10000));
  EXPECT_EQ(input.matched_array_writers(), 0) << "source: bodies makes no array reader";
  ObstacleSet set;
  set.count = 1;
  set.items[0].id = 9;
  set.items[0].radius_m = 0.3;
  set.items[0].height_m = 2;
  set.items[0].detection_radius_m = 0.7;
  set.items[0].zone_extent_m = {0.2, 0.2, 0.2};
  lfc_msgs::msg::ObstacleArray am;
  to_msg(set, "world", am);
  geometry_msgs::msg::PoseStamped pm;
  ObstacleSet out;
  ObstacleInput::PollResult r;
  for (int i = 0; i < 1000 && r.bodies.appeared == 0; ++i) {
    (void)arrays.write(am);
    to_msg(Eigen::Vector3d(0.5, -0.5, 1), Eigen::Quaterniond::Identity(), lfc::realtime_now_ns(), "world", pm);
    ASSERT_TRUE(box.write(pm));
    r = input.poll(out, lfc::mono_now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(r.bodies.appeared, 1u);
  EXPECT_TRUE(r.changed);
  ASSERT_EQ(out.count, 1u) << "the body only";
  EXPECT_EQ(out.items[0].id, 7u);
  EXPECT_EQ(out.items[0].shape, ObstacleShape::Sphere);
  EXPECT_EQ(out.items[0].zone_gain_mps, (Vec3{6, 6, 1})) << "the zone's gain reaches the set";
  EXPECT_EQ(input.accepted_arrays(), 0u);
  // Silent for longer than body_timeout_ms: dropped, reported once.
  const std::int64_t silent_from = lfc::mono_now_ns();
  r = input.poll(out, silent_from + 100'000'000);
  EXPECT_EQ(out.count, 1u) << "kept within the timeout";
  EXPECT_EQ(r.bodies.dropped, 0u);
  r = input.poll(out, silent_from + 300'000'000);
  EXPECT_EQ(r.bodies.dropped, 1u);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(out.count, 0u);
  r = input.poll(out, silent_from + 400'000'000);
  EXPECT_EQ(r.bodies.dropped, 0u) << "once";
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(input.body(0).drops(), 1u);
}

TEST(Qos, IncompatibleReliabilityIsDetectedByName) {
  const int domain = test_domain();
  Participant a(domain, default_qos_file());
  Participant b(domain, default_qos_file());
  const TypeInfo* t = find_type_by_ros_name("lfc_msgs/msg/FlightMode");
  ReaderBase reliable(a, "rt/lfc_test/mode", t->make_type(), QosClass::State);
  WriterBase best_effort(b, "rt/lfc_test/mode", t->make_type(), QosClass::Stream);
  for (int i = 0; i < 1000 && (reliable.status().incompatible_count.load() == 0 ||
                              best_effort.status().incompatible_count.load() == 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(reliable.status().incompatible_count.load(), 0u);
  EXPECT_STREQ(qos_policy_name(reliable.status().last_incompatible_policy.load()), "RELIABILITY");
  EXPECT_EQ(reliable.status().matched.load(), 0);
  EXPECT_GT(best_effort.status().incompatible_count.load(), 0u);
}

/// A fleet vehicle "b" of the fleet a, b, c: its CommandSubscriber also reads the fleet topic.
struct FleetCommandLink : ::testing::Test {
  const int domain = test_domain();
  const TopicNames topics = TopicNames::with_prefix("rt/lfc_test/b/lfc");
  const FleetCommandAddress address{"rt/lfc_test/fleet/command", "b", {"a", "b", "c"}};
  Participant daemon{domain, default_qos_file()};
  CommandSubscriber sub{daemon, topics, command::CommandLimits{}, &address};
  Participant client{domain, default_qos_file()};
  Writer<lfc_msgs::msg::FleetCommandPubSubType> w{client, address.topic, QosClass::Command};
  Reader<lfc_msgs::msg::CommandAckPubSubType> acks{client, topics.command_ack, QosClass::Command};

  void SetUp() override {
    ASSERT_TRUE(w.wait_for_readers(1, 5000));
    ASSERT_TRUE(test::wait_until([&] { return acks.status().matched.load() == 1 && sub.matched_ack_readers() == 1; },
                                 10000));
  }
  static lfc_msgs::msg::FleetCommand fleet_command(std::uint32_t id, std::uint8_t kind, std::vector<std::string> names,
                                                   std::int64_t start_ns = 0) {
    lfc_msgs::msg::FleetCommand f;
    f.command().request_id(id);
    f.command().client_id(0x2f);
    f.command().stamp(to_time_msg(lfc::realtime_now_ns()));
    f.command().kind(kind);
    f.command().trajectory("fleet_triangle_sil");
    f.command().speed_mps(0.5);  // start_trajectory's validator wants a speed in (0, max]
    f.start_time(to_time_msg(start_ns));
    for (const std::string& n : names) f.vehicles().push_back(n);
    return f;
  }
  bool poll_within(command::CommandRequest& req, int timeout_ms) {
    for (int i = 0; i < timeout_ms / 5; ++i) {
      if (sub.poll(req)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
};

TEST_F(FleetCommandLink, OnlyCommandsAddressedToThisVehicleReachItWithTheirStartTime) {
  const std::int64_t start = lfc::realtime_now_ns() + 3'000'000'000LL;
  ASSERT_TRUE(w.write(fleet_command(1, 1, {"a", "c"})));            // arm a and c: not b
  ASSERT_TRUE(w.write(fleet_command(2, 5, {"a", "b", "c"}, start)));  // start_trajectory for all three
  command::CommandRequest req;
  ASSERT_TRUE(poll_within(req, 5000)) << sub.rejected() << " rejected, last: " << sub.last_rejection().reason.view();
  EXPECT_EQ(req.request_id, 2u);
  EXPECT_EQ(req.kind, command::CommandKind::StartTrajectory);
  EXPECT_TRUE(req.fleet);
  EXPECT_EQ(req.start_realtime_ns, start);
  EXPECT_EQ(sub.fleet_received(), 2u);
  EXPECT_EQ(sub.fleet_not_addressed(), 1u);
  ASSERT_TRUE(w.write(fleet_command(3, 4, {})));  // land: no names, every vehicle
  ASSERT_TRUE(poll_within(req, 5000)) << sub.rejected() << " rejected, last: " << sub.last_rejection().reason.view()
                                      << "; fleet received " << sub.fleet_received();
  EXPECT_EQ(req.request_id, 3u);
  EXPECT_EQ(req.kind, command::CommandKind::Land);
}

TEST_F(FleetCommandLink, AnUnknownNameIsRefusedWithTheReasonEvenWhenThisVehicleIsNamed) {
  ASSERT_TRUE(w.write(fleet_command(7, 1, {"b", "zz"})));
  command::CommandRequest req;
  EXPECT_FALSE(poll_within(req, 1000)) << "nothing reaches the daemon";
  EXPECT_EQ(sub.fleet_malformed(), 1u);
  lfc_msgs::msg::CommandAck a;
  fdds::SampleInfo info;
  bool got = false;
  for (int i = 0; i < 1000 && !got; ++i) {
    got = acks.take(a, info);
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(a.request_id(), 7u);
  EXPECT_FALSE(a.accepted());
  EXPECT_STREQ(a.reason().c_str(), "rejected: fleet command names unknown vehicle 'zz' (fleet: a, b, c)");
}

}  // namespace
}  // namespace lfc::dds
