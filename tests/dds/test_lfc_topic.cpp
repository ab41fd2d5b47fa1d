// lfc-topic against publishers in other processes: list, echo (plain and --json), hz, pub of a
// pose and of commands, the named errors (unknown topic, type mismatch, QoS incompatibility),
// and record -> an MCAP file that @mcap/core (Node.js) reads back with every message and schema
// accounted for, then export to CSV.
#include "lfc/common/clock.hpp"
#include "lfc/dds/command_subscriber.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/mcap/mcap.hpp"
#include "lfc/dds/mocap_reader.hpp"
#include "lfc/topic/type_registry.hpp"
#include "mcap_core.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace lfc::dds {
namespace {

using test::Child;
using test::run;
using test::test_domain;

std::string tool(const std::string& args) {
  return std::string(LFC_TOPIC_BIN) + " --domain " + std::to_string(test_domain()) + " " + args;
}

std::vector<std::string> pub_args(const std::vector<std::string>& extra) {
  std::vector<std::string> a{LFC_TOPIC_BIN, "--domain", std::to_string(test_domain()), "pub"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

TEST(LfcTopic, ListShowsTopicsTypesAndCountsFromAnotherProcess) {
  Child pub(pub_args({"rt/lfc_test/list/pose", "--pose", "0", "0", "1", "--rate", "50", "--count", "1000"}));
  Participant p(test_domain(), default_qos_file());
  Reader<geometry_msgs::msg::PoseStampedPubSubType> sub(p, "rt/lfc_test/list/pose", QosClass::Stream);
  for (int i = 0; i < 1000 && sub.status().matched.load() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(sub.status().matched.load(), 1) << "the publisher process is up";
  const auto r = run(tool("list --duration 3"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  bool found = false;
  for (const auto& l : lines_of(r.out)) {
    if (l.rfind("rt/lfc_test/list/pose ", 0) != 0) continue;
    found = true;
    std::istringstream in(l);
    std::string topic, type;
    int pubs = 0, subs = 0;
    in >> topic >> type >> pubs >> subs;
    EXPECT_EQ(type, "geometry_msgs::msg::dds_::PoseStamped_");
    EXPECT_EQ(pubs, 1);
    EXPECT_EQ(subs, 1);
  }
  EXPECT_TRUE(found) << r.out;
}

TEST(LfcTopic, EchoDecodesEachSampleOnOneLineAndJsonUsesIdlNames) {
  const TypeInfo* t = find_type_by_ros_name("lfc_msgs/msg/Reference");
  Child pub(pub_args({"rt/lfc_test/echo/ref", "--type", t->ros_name, "--example", "--seed", "5", "--rate", "50",
                      "--count", "1000"}));
  OwnedSample expected(*t);
  t->fill_example(expected.get(), 5);
  auto r = run(tool("echo rt/lfc_test/echo/ref --json --count 3 --timeout 10"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto l = lines_of(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  for (const auto& line : l) EXPECT_EQ(line, expected.text(TextStyle::Json));
  EXPECT_NE(l[0].find("\"ideal_position_m\":{\"x\":"), std::string::npos);
  r = run(tool("echo rt/lfc_test/echo/ref --count 1 --timeout 10"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(lines_of(r.out).at(0), expected.text(TextStyle::Plain));
}

TEST(LfcTopic, HzMeasuresRateIntervalsAndJitter) {
  Child pub(pub_args({"rt/lfc_test/hz/pose", "--pose", "0", "0", "1", "--rate", "50", "--count", "1000"}));
  const auto r = run(tool("hz rt/lfc_test/hz/pose --duration 3.5 --timeout 10"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto l = lines_of(r.out);
  ASSERT_GE(l.size(), 2u) << r.out;
  double rate = 0, mn = 0, mx = 0, jitter = 0;
  ASSERT_EQ(std::sscanf(l.back().c_str(), "rt/lfc_test/hz/pose: rate %lf Hz  min %lf ms  max %lf ms  jitter %lf ms",
                        &rate, &mn, &mx, &jitter), 4)
      << l.back();
  EXPECT_NEAR(rate, 50.0, 5.0) << l.back();
  EXPECT_LE(mn, 20.0);
  EXPECT_GE(mx, 20.0);
  EXPECT_GE(jitter, 0.0);
}

TEST(LfcTopic, PubPoseFeedsTheMocapReader) {
  Participant p(test_domain(), default_qos_file());
  MocapReader reader(p, "rt/vrpn_mocap/lfc_test/pose", mocap::MocapConfig{});
  Child pub(pub_args({"rt/vrpn_mocap/lfc_test/pose", "--pose", "1.5", "-2", "0.75", "--yaw-deg", "90", "--rate",
                      "100", "--count", "1000"}));
  MocapState s;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) got = reader.wait_and_take(100'000'000, s).status == MocapReader::Status::Sample;
  ASSERT_TRUE(got);
  EXPECT_EQ(eig(s.measured_pos_W_m), Eigen::Vector3d(1.5, -2, 0.75));
  EXPECT_NEAR((eigq(s.q_WB) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-9);
}

TEST(LfcTopic, PubCommandWaitsForTheAckAndReportsRejections) {
  Participant p(test_domain(), default_qos_file());
  const TopicNames topics;  // the defaults: rt/lfc/command and rt/lfc/command_ack
  CommandSubscriber sub(p, topics, command::CommandLimits{});
  std::atomic<bool> stop{false};
  std::thread daemon([&] {
    command::CommandRequest c;
    while (!stop) {
      if (sub.poll(c)) sub.ack(c, c.kind != command::CommandKind::Land, "not flying");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  auto r = run(tool("pub rt/lfc/command --command takeoff --altitude 1.2 --request-id 41"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("ack request_id 41: accepted"), std::string::npos) << r.out;
  r = run(tool("pub rt/lfc/command --command takeoff --altitude 9 --request-id 42"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("ack request_id 42: rejected: altitude_m 9 is outside [0.2, 3]"), std::string::npos) << r.out;
  r = run(tool("pub rt/lfc/command --command land --request-id 43"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("ack request_id 43: rejected: not flying"), std::string::npos) << r.out;
  r = run(tool("pub rt/lfc/command --command 77 --request-id 44"));
  EXPECT_NE(r.out.find("rejected: unknown command kind 77"), std::string::npos) << r.out;
  stop = true;
  daemon.join();
}

// `command`: a session of commands, one per stdin line, each acked on its own line; a bad line
// is reported with its number and the session goes on to the next.
TEST(LfcTopic, CommandSessionAcksEachStdinLineAndReportsBadLines) {
  Participant p(test_domain(), default_qos_file());
  const TopicNames topics;
  CommandSubscriber sub(p, topics, command::CommandLimits{});
  std::atomic<bool> stop{false};
  std::atomic<int> received{0};
  std::thread daemon([&] {
    command::CommandRequest c;
    while (!stop) {
      if (sub.poll(c)) {
        ++received;
        sub.ack(c, c.kind != command::CommandKind::Land, "not flying");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const auto r = run("printf '# a flight\\ntakeoff --altitude 1.2 --request-id 51\\n\\ntakeoff --speed fast\\n"
                     "land --request-id 53\\narm --request-id 54\\n' | " + tool("command rt/lfc/command"));
  stop = true;
  daemon.join();
  EXPECT_EQ(r.exit_code, 1) << r.out;  // one rejection and one bad line
  const auto lines = lines_of(r.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), "ready (DDS unauthenticated)");
  EXPECT_NE(r.out.find("ack request_id 51: accepted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error: line 4: --speed: 'fast' is not a number"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ack request_id 53: rejected: not flying"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ack request_id 54: accepted"), std::string::npos) << r.out;
  EXPECT_EQ(received.load(), 3) << "the bad line sent nothing";
}

TEST(LfcTopic, UnknownTopicIsReportedByName) {
  const auto r = run(tool("echo rt/lfc_test/nobody --timeout 1"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.out.find("unknown topic rt/lfc_test/nobody: no publisher on domain " + std::to_string(test_domain())),
            std::string::npos)
      << r.out;
}

TEST(LfcTopic, TypeMismatchIsReportedByName) {
  Child pub(pub_args({"rt/lfc_test/mismatch", "--pose", "0", "0", "1", "--rate", "50", "--count", "1000"}));
  const auto r = run(tool("echo rt/lfc_test/mismatch --type nav_msgs/msg/Odometry --timeout 10 --count 1"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.out.find("type mismatch on rt/lfc_test/mismatch: publishers use geometry_msgs::msg::dds_::PoseStamped_, "
                       "--type asked for nav_msgs::msg::dds_::Odometry_"),
            std::string::npos)
      << r.out;
}

TEST(LfcTopic, QosIncompatibilityIsReportedByName) {
  Participant p(test_domain(), default_qos_file());
  const TypeInfo* t = find_type_by_ros_name("lfc_msgs/msg/FlightMode");
  ReaderBase reliable(p, "rt/lfc_test/qos/mode", t->make_type(), QosClass::State);
  const auto r = run(tool("pub rt/lfc_test/qos/mode --type lfc_msgs/msg/FlightMode --example --qos-class stream "
                          "--wait-subscribers 1 --timeout 5 --count 1"));
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("QoS incompatibility on rt/lfc_test/qos/mode: policy RELIABILITY"), std::string::npos) << r.out;
}

// --config with a fleet vehicle's file (fleet.name): its topics are under the vehicle's name, as
// lfcd has them, with their QoS classes: the mode topic is reliable, transient local. Read as an
// unknown topic (rt/lfc/mode's class not matching), the writer would be best effort and the
// vehicle's reliable reader would refuse it.
TEST(LfcTopic, ConfigOfAFleetVehiclePutsItsTopicsUnderItsName) {
  const std::string file =
      (std::filesystem::temp_directory_path() / ("lfc_topic_fleet_" + std::to_string(::getpid()) + ".yaml")).string();
  const auto config = [&](const std::string& name) {
    std::ofstream(file) << "dds:\n  domain_id: " << test_domain() << "\nfleet:\n  name: " << name << "\n";
  };
  config("b");
  Participant p(test_domain(), default_qos_file());
  const TypeInfo* t = find_type_by_ros_name("lfc_msgs/msg/FlightMode");
  ReaderBase reliable(p, "rt/b/lfc/mode", t->make_type(), QosClass::State);
  auto r = run(std::string(LFC_TOPIC_BIN) + " --config " + file +
               " pub rt/b/lfc/mode --type lfc_msgs/msg/FlightMode --example --wait-subscribers 1 --timeout 10 --count 1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  config("'b/c'");
  r = run(std::string(LFC_TOPIC_BIN) + " --config " + file + " list --duration 1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("fleet.name: 'b/c' is not a topic namespace"), std::string::npos) << r.out;
  std::filesystem::remove(file);
}

TEST(LfcTopic, RecordWritesMcapThatMcapCoreReadsBackAndExportWritesCsv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lfc_record_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "rec.mcap").string();
  Child a(pub_args({"rt/lfc_test/rec/pose", "--pose", "1", "2", "3", "--rate", "100", "--count", "2000"}));
  Child b(pub_args({"rt/lfc_test/rec/health", "--type", "lfc_msgs/msg/Health", "--example", "--rate", "20", "--count",
                    "400"}));
  Child c(pub_args({"rt/lfc_test/rec/odom", "--type", "nav_msgs/msg/Odometry", "--example", "--rate", "50", "--count",
                    "1000"}));
  const auto r = run(tool("record --out " + file +
                          " rt/lfc_test/rec/pose rt/lfc_test/rec/health rt/lfc_test/rec/odom --duration 3 --discover 10"));
  ASSERT_EQ(r.exit_code, 0) << r.out;

  // Our reader: what was written.
  const mcap::File f = mcap::read(file);
  ASSERT_EQ(f.channels.size(), 3u);
  ASSERT_EQ(f.schemas.size(), 3u);
  std::map<std::uint16_t, std::size_t> ours;
  for (const auto& m : f.messages) ++ours[m.channel_id];
  ASSERT_EQ(ours.size(), 3u) << "every topic recorded something";

  // The independent reader: @mcap/core on Node.js.
  const mcap::test::Facts node = mcap::test::mcap_core_read(file);
  ASSERT_EQ(node.exit_code, 0) << node.out;
  std::map<std::uint16_t, std::size_t> theirs;
  std::map<std::uint16_t, std::size_t> cdr;
  std::set<std::string> schemas;
  std::set<std::string> topics;
  std::set<std::string> dds_topics;
  for (const auto& w : node.lines) {
    ASSERT_FALSE(w.empty()) << node.out;
    const std::string& what = w[0];
    if (what == "count" || what == "cdr") {
      (what == "count" ? theirs : cdr)[static_cast<std::uint16_t>(std::stoi(w[1]))] = std::stoul(w[2]);
    } else if (what == "schema") {
      EXPECT_EQ(w[3], "ros2idl");
      EXPECT_EQ(w[5], "true") << w[2];
      EXPECT_EQ(w[6], "true") << w[2] << ": rosbag2's delimiter before the root definition";
      schemas.insert(w[2]);
    } else if (what == "channel") {
      EXPECT_EQ(w[4], "cdr");
      topics.insert(w[2]);
    } else if (what == "channel_meta") {
      dds_topics.insert(w[2]);
      EXPECT_EQ(w[3], "yaml") << "offered_qos_profiles on every channel";
      EXPECT_EQ(w[4], "1") << "one profile: one writer";
    } else if (what == "header") {
      EXPECT_EQ(w[1], "ros2");
    } else if (what == "metadata") {
      EXPECT_EQ(w[1], "lfc");
      EXPECT_NE(node.out.find("version="), std::string::npos);
      EXPECT_NE(node.out.find("vehicle=lfc"), std::string::npos);
    } else {
      EXPECT_TRUE(what == "stats" || what == "chunks" || what == "indexed" || what == "indexed_count" || what == "done")
          << node.out;
    }
  }
  EXPECT_EQ(node.all("indexed").size(), 1u) << "opened through its indexes";
  EXPECT_EQ(theirs, ours);
  EXPECT_EQ(cdr, ours) << "every payload starts with a CDR encapsulation header";
  EXPECT_EQ(schemas, (std::set<std::string>{"geometry_msgs/msg/PoseStamped", "lfc_msgs/msg/Health", "nav_msgs/msg/Odometry"}));
  EXPECT_EQ(topics, (std::set<std::string>{"/lfc_test/rec/pose", "/lfc_test/rec/health", "/lfc_test/rec/odom"}))
      << "ROS names";
  EXPECT_EQ(dds_topics, (std::set<std::string>{"rt/lfc_test/rec/pose", "rt/lfc_test/rec/health", "rt/lfc_test/rec/odom"}))
      << "the DDS names in the channel metadata";

  // Export: one CSV per topic, one row per message.
  const auto e = run(std::string(LFC_TOPIC_BIN) + " export " + file + " --csv " + (dir / "csv").string());
  ASSERT_EQ(e.exit_code, 0) << e.out;
  for (const auto& [id, ch] : f.channels) {
    std::string name;
    for (const char x : ch.topic.substr(1)) name += std::isalnum(static_cast<unsigned char>(x)) || x == '_' ? x : '_';
    std::ifstream csv(dir / "csv" / (name + ".csv"));
    ASSERT_TRUE(csv) << name;
    std::string header;
    std::getline(csv, header);
    std::size_t rows = 0;
    for (std::string l; std::getline(csv, l);) ++rows;
    EXPECT_EQ(rows, ours[id]) << ch.topic;
    if (ch.topic == "/lfc_test/rec/pose") {
      EXPECT_EQ(header.rfind("log_time_ns,header.stamp.sec,", 0), 0u) << header;
    }
  }
  fs::remove_all(dir);
}

// A writer of a fixed-size type (Point) that comes and goes before another topic's writer
// appears, one of a variable-size type (PoseStamped) that comes later, and one (Health) that
// spans both: record takes each from the moment its writer appears, so each writer, waiting for
// its subscriber, finds one at once, and every sample of each is in the file.
TEST(LfcTopic, RecordTakesEachTopicFromItsWriterOnAndLosesNoSampleOfLateOrLeavingWriters) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("lfc_late_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "late.mcap").string();
  const std::string a = "rt/lfc_test/late/a", b = "rt/lfc_test/late/b", c = "rt/lfc_test/late/c";
  Child rec({LFC_TOPIC_BIN, "--domain", std::to_string(test_domain()), "record", "--out", file, a, b, c, "--duration", "14"});
  std::this_thread::sleep_for(std::chrono::seconds(1));
  auto writer = [](const std::string& topic, const char* type, int count) {
    return pub_args({topic, "--type", type, "--example", "--count", std::to_string(count), "--rate", "10",
                     "--qos-class", "command", "--wait-subscribers", "1", "--timeout", "5"});
  };
  Child health(pub_args({c, "--type", "lfc_msgs/msg/Health", "--example", "--count", "30", "--rate", "10", "--qos-class",
                         "command", "--wait-subscribers", "1", "--timeout", "5"}));
  Child point(writer(a, "geometry_msgs/msg/Point", 3));
  EXPECT_EQ(point.wait_ms(15000), 0) << "the Point writer found record's reader before any other topic had a writer";
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the Point writer is gone
  Child pose(writer(b, "geometry_msgs/msg/PoseStamped", 5));
  EXPECT_EQ(pose.wait_ms(15000), 0);
  EXPECT_EQ(health.wait_ms(15000), 0);
  ASSERT_EQ(rec.wait_ms(30000), 0);
  const mcap::File f = mcap::read(file);
  std::map<std::string, std::size_t> per_topic;
  for (const auto& m : f.messages) ++per_topic[f.channels.at(m.channel_id).topic];
  EXPECT_EQ(per_topic, (std::map<std::string, std::size_t>{{"/lfc_test/late/a", 3}, {"/lfc_test/late/b", 5},
                                                           {"/lfc_test/late/c", 30}}));
  const mcap::test::Facts node = mcap::test::mcap_core_read(file);
  EXPECT_EQ(node.exit_code, 0) << node.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lfc::dds
