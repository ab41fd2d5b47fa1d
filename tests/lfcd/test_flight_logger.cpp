// lfcd's onboard flight logger, driven through its tap as the DDS endpoints drive it (no DDS):
// one file per flight with the pre-arm window, the ros2 profile on every channel, rotation at
// the size limit, and a full disk or an unwritable folder stopping the logging, never the caller.
#include "lfc/mcap/mcap.hpp"
#include "logger/flight_logger.hpp"
#include "mcap_core.hpp"
#include "source_dir.hpp"

#include "geometry_msgs/msg/PoseStamped.h"
#include "nav_msgs/msg/Odometry.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

namespace lfc::lfcd {
namespace {

namespace fs = std::filesystem;

class FlightLoggerTest : public ::testing::Test {
 protected:
  FlightLoggerTest()
      : cfg(DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml")),
        dir(fs::temp_directory_path() / ("lfc_flight_logs_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(dir);
    cfg.logging.folder = dir.string();
    cfg.logging.pre_arm_s = 1.0;
    cfg.logging.post_disarm_s = 0.2;
    cfg.logging.min_free_mb = 0;
  }
  ~FlightLoggerTest() override { fs::remove_all(dir); }

  void set_state(flight::State s) {
    ReferenceState r;
    r.state = s;
    reference.write(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));  // the logger thread sees it
  }
  std::vector<fs::path> logs() const {
    std::vector<fs::path> out;
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }

  DaemonConfig cfg;
  fs::path dir;
  rt::LatestValue<ReferenceState> reference;
  nav_msgs::msg::Odometry odom;
  geometry_msgs::msg::PoseStamped pose;
};

TEST_F(FlightLoggerTest, OneFilePerFlightWithThePreArmWindowEverySampleAndTheRos2Profile) {
  FlightLogger logger(cfg, reference);
  const int odom_id = logger.attach("rt/lfc/odom", "nav_msgs::msg::dds_::Odometry_", true, {false, false, 1});
  const int pose_id = logger.attach("rt/vrpn_mocap/lfc1/pose", "geometry_msgs::msg::dds_::PoseStamped_", false, {false, false, 1});
  EXPECT_EQ(logger.attach("rt/x", "some::Unknown_", true, {}), -1) << "a type with no schema is not tapped";
  ASSERT_GE(odom_id, 0);
  ASSERT_GE(pose_id, 0);
  logger.start();
  set_state(flight::State::kDisarmed);
  for (int i = 0; i < 10; ++i) logger.on_sample(odom_id, &odom);  // within pre_arm_s of arming
  set_state(flight::State::kArmed);
  for (int i = 0; i < 20; ++i) logger.on_sample(pose_id, &pose);
  set_state(flight::State::kMission);
  for (int i = 0; i < 5; ++i) logger.on_sample(odom_id, &odom);
  set_state(flight::State::kDisarmed);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // past post_disarm_s: the file is closed
  for (int i = 0; i < 7; ++i) logger.on_sample(odom_id, &odom);  // after the flight
  logger.stop();

  const auto files = logs();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_NE(files[0].filename().string().find("_" + cfg.vehicle.name + ".mcap"), std::string::npos) << files[0];
  const mcap::File f = mcap::read(files[0].string());
  EXPECT_TRUE(f.has_summary);
  std::map<std::string, int> per_topic;
  for (const auto& m : f.messages) ++per_topic[f.channels.at(m.channel_id).topic];
  EXPECT_EQ(per_topic, (std::map<std::string, int>{{"/lfc/odom", 15}, {"/vrpn_mocap/lfc1/pose", 20}}));
  for (const auto& [id, ch] : f.channels) {
    EXPECT_EQ(ch.metadata.at("dds_topic").rfind("rt/", 0), 0u);
    EXPECT_EQ(ch.metadata.at("offered_qos_profiles").rfind("- history: 1\n  depth: 1\n  reliability: 2\n", 0), 0u);
  }
  ASSERT_EQ(f.metadata.size(), 1u);
  EXPECT_EQ(f.metadata[0].entries.at("vehicle"), cfg.vehicle.name);
  EXPECT_EQ(f.metadata[0].entries.at("writer"), "lfcd onboard log");
  const json::Json s = logger.summary();
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["handed_over"], 22);
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["logged"], 15);
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["outside_flight"], 7);
  const mcap::test::Facts core = mcap::test::mcap_core_read(files[0].string());
  EXPECT_EQ(core.exit_code, 0) << core.out;
  EXPECT_EQ(core.all("indexed").size(), 1u) << core.out;
}

TEST_F(FlightLoggerTest, AFileReachingTheSizeLimitIsRotatedIntoTheNextPart) {
  cfg.logging.max_file_mb = 1;
  FlightLogger logger(cfg, reference);
  const int id = logger.attach("rt/lfc/odom", "nav_msgs::msg::dds_::Odometry_", true, {false, false, 1});
  logger.start();
  set_state(flight::State::kArmed);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int batch = 0; batch < 40; ++batch) {  // 4000 samples of ~700 incompressible bytes: 2.8 MB
    for (int i = 0; i < 100; ++i) {
      for (double& c : odom.pose().covariance()) c = u(rng);
      for (double& c : odom.twist().covariance()) c = u(rng);
      logger.on_sample(id, &odom);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  logger.stop();
  const auto files = logs();
  ASSERT_GE(files.size(), 2u);
  EXPECT_NE(files[1].filename().string().find("_part2.mcap"), std::string::npos) << files[1];
  std::size_t total = 0;
  for (const auto& p : files) {
    EXPECT_LT(fs::file_size(p), 1'400'000u) << p << ": closed near max_file_mb";
    total += mcap::read(p.string()).messages.size();
  }
  // Every sample is in a part or counted as dropped (a full queue, on a machine so loaded that
  // the logger thread missed 100 ms): none is lost silently.
  const auto dropped = logger.summary()["lanes"]["telemetry"]["dropped_queue_full"].get<std::size_t>();
  EXPECT_EQ(total + dropped, 4000u);
  EXPECT_LT(dropped, 400u);
}

TEST_F(FlightLoggerTest, ALaneTakesSamplesFromItsFirstThreadOnlyAndCountsAnyOther) {
  FlightLogger logger(cfg, reference);
  const int odom_id = logger.attach("rt/lfc/odom", "nav_msgs::msg::dds_::Odometry_", true, {false, false, 1});
  const int pose_id = logger.attach("rt/vrpn_mocap/lfc1/pose", "geometry_msgs::msg::dds_::PoseStamped_", false, {false, false, 1});
  logger.on_sample(odom_id, &odom);  // before start(): start-up code owns no lane afterwards
  logger.start();
  set_state(flight::State::kArmed);
  std::thread telemetry([&] {
    for (int i = 0; i < 5; ++i) logger.on_sample(odom_id, &odom);  // the telemetry lane's producer
  });
  telemetry.join();
  for (int i = 0; i < 3; ++i) logger.on_sample(odom_id, &odom);  // a second producer on that lane
  std::thread mocap([&] {
    for (int i = 0; i < 4; ++i) logger.on_sample(pose_id, &pose);  // its own lane
  });
  mocap.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  logger.stop();
  const json::Json s = logger.summary();
  EXPECT_EQ(s["lanes"]["telemetry"]["refused_wrong_thread"], 3) << s.dump();
  EXPECT_EQ(s["lanes"]["mocap"]["refused_wrong_thread"], 0) << s.dump();
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["handed_over"], 9);
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["logged"], 6) << "the one before start() and the telemetry thread's five";
  EXPECT_EQ(s["topics"]["rt/vrpn_mocap/lfc1/pose"]["logged"], 4);
}

TEST_F(FlightLoggerTest, AFullDiskStopsTheLoggingWithAWarningNeverTheCaller) {
  cfg.logging.min_free_mb = 1e6;  // more than any disk here has free: as a full disk
  FlightLogger logger(cfg, reference);
  const int id = logger.attach("rt/lfc/odom", "nav_msgs::msg::dds_::Odometry_", true, {false, false, 1});
  logger.start();
  set_state(flight::State::kArmed);
  for (int i = 0; i < 10; ++i) logger.on_sample(id, &odom);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  logger.stop();
  EXPECT_TRUE(logs().empty());
  const json::Json s = logger.summary();
  ASSERT_EQ(s["failures"].size(), 1u);
  EXPECT_NE(s["failures"][0].get<std::string>().find("MB free, under logging.min_free_mb (1000000)"), std::string::npos)
      << s.dump();
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["logged"], 0);
  EXPECT_EQ(s["topics"]["rt/lfc/odom"]["outside_flight"], 10);
}

TEST_F(FlightLoggerTest, AnUnwritableFolderStopsTheLoggingWithItsReason) {
  cfg.logging.folder = "/proc/lfc-no-such-folder";
  FlightLogger logger(cfg, reference);
  const int id = logger.attach("rt/lfc/odom", "nav_msgs::msg::dds_::Odometry_", true, {false, false, 1});
  logger.start();
  set_state(flight::State::kArmed);
  logger.on_sample(id, &odom);
  logger.stop();
  const json::Json s = logger.summary();
  ASSERT_EQ(s["failures"].size(), 1u) << s.dump();
  EXPECT_NE(s["failures"][0].get<std::string>().find("/proc/lfc-no-such-folder"), std::string::npos) << s.dump();
}

}  // namespace
}  // namespace lfc::lfcd
