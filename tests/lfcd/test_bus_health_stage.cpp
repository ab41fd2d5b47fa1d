// BusHealthStage: the bus report, judged by hand from DroneCAN trackers on the shipped configuration.
#include "threads/can_interface/bus_health_stage.hpp"

#include "lfc/lfcd/daemon_config.hpp"
#include "source_dir.hpp"

#include <gtest/gtest.h>

#include <string>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class BusHealthStageTest : public ::testing::Test {
 protected:
  explicit BusHealthStageTest(OutputMode mode = OutputMode::kAttitude)
      : cfg(load(mode)), stage(cfg) {}

  static DaemonConfig load(OutputMode mode) {
    DaemonConfig c = DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml");
    c.output_mode = mode;
    return c;
  }

  /// Every node heard at `t`: the FC's NodeStatus and every ESC's NodeStatus and esc.Status.
  void hear_all(std::int64_t t, std::uint32_t esc_errors = 0) {
    nodes.update(cfg.can.fc_node_id, dronecan::NodeStatus{}, t);
    for (std::size_t i = 0; i < cfg.can.esc_node_ids.size(); ++i) {
      nodes.update(cfg.can.esc_node_ids[i], dronecan::NodeStatus{}, t);
      dronecan::EscStatus e;
      e.esc_index = static_cast<std::uint8_t>(i);
      e.error_count = esc_errors;
      e.rpm = 1000 + static_cast<std::int32_t>(i);
      escs.update(cfg.can.esc_node_ids[i], e, t);
    }
    ahrs_ns = t;
  }

  const BusHealth& at(std::int64_t now) {
    const BusReadings r{nodes, escs, ahrs_ns, 3, 5, true};
    return stage.step(r, now);
  }

  DaemonConfig cfg;
  BusHealthStage stage;
  dronecan::NodeTracker nodes;
  dronecan::EscStatusTracker escs;
  std::int64_t ahrs_ns = 0;
};

TEST_F(BusHealthStageTest, EverythingFreshIsOnlineAndHealthyAndTheCountersPassThrough) {
  hear_all(1000 * kMs);
  const BusHealth& h = at(1010 * kMs);
  EXPECT_TRUE(h.attitude_online);
  EXPECT_TRUE(h.fc_node_online);
  EXPECT_TRUE(h.escs_online);
  EXPECT_TRUE(h.escs_healthy);
  EXPECT_EQ(h.esc_count, cfg.can.esc_node_ids.size());
  EXPECT_EQ(h.escs[2].rpm, 1002);
  EXPECT_EQ(h.escs[2].age_ns, 10 * kMs);
  EXPECT_EQ(h.ahrs_age_ns, 10 * kMs);
  EXPECT_EQ(h.rx_malformed, 3u);
  EXPECT_EQ(h.tx_failures, 5u);
  EXPECT_TRUE(h.link_up);
  EXPECT_EQ(h.stamp_ns, 1010 * kMs);
}

TEST_F(BusHealthStageTest, NothingHeardIsOfflineWithNoAges) {
  const BusHealth& h = at(1000 * kMs);
  EXPECT_FALSE(h.attitude_online);
  EXPECT_FALSE(h.fc_node_online);
  EXPECT_FALSE(h.escs_online);
  EXPECT_EQ(h.ahrs_age_ns, -1);
  EXPECT_EQ(h.escs[0].age_ns, -1);
}

TEST_F(BusHealthStageTest, AhrsOlderThanItsTimeoutTakesTheAttitudeControllerOfflineNotTheNode) {
  hear_all(1000 * kMs);
  ahrs_ns = 1000 * kMs - static_cast<std::int64_t>((cfg.can.ahrs_timeout_ms + 1.0) * 1e6);
  const BusHealth& h = at(1000 * kMs);
  EXPECT_FALSE(h.attitude_online);
  EXPECT_TRUE(h.fc_node_online);
}

TEST_F(BusHealthStageTest, CriticalFlightControllerIsNotAnAttitudeControllerButIsStillOnline) {
  hear_all(1000 * kMs);
  dronecan::NodeStatus critical;
  critical.health = dronecan::NodeStatus::kHealthCritical;
  nodes.update(cfg.can.fc_node_id, critical, 1000 * kMs);
  const BusHealth& h = at(1001 * kMs);
  EXPECT_FALSE(h.attitude_online);
  EXPECT_TRUE(h.fc_node_online);
  EXPECT_EQ(h.fc_health, dronecan::NodeStatus::kHealthCritical);
}

class BusHealthStageMotors : public BusHealthStageTest {
 protected:
  BusHealthStageMotors() : BusHealthStageTest(OutputMode::kMotors) {}
};

TEST_F(BusHealthStageMotors, MotorsModeNeedsOnlyAFreshAhrs) {
  ahrs_ns = 1000 * kMs;  // no flight controller NodeStatus at all
  EXPECT_TRUE(at(1001 * kMs).attitude_online);
  EXPECT_FALSE(at(1001 * kMs).fc_node_online);
}

TEST_F(BusHealthStageTest, AnEscSilentPastItsTimeoutIsOffline) {
  hear_all(1000 * kMs);
  const std::int64_t later = 1000 * kMs + static_cast<std::int64_t>((cfg.can.esc_status_timeout_ms + 1.0) * 1e6);
  // Everything else heard again; ESC 1's esc.Status not.
  nodes.update(cfg.can.fc_node_id, dronecan::NodeStatus{}, later);
  for (std::size_t i = 0; i < cfg.can.esc_node_ids.size(); ++i) {
    if (i == 1) continue;
    dronecan::EscStatus e;
    e.esc_index = static_cast<std::uint8_t>(i);
    escs.update(cfg.can.esc_node_ids[i], e, later);
  }
  ahrs_ns = later;
  const BusHealth& h = at(later);
  EXPECT_FALSE(h.escs[1].online);
  EXPECT_TRUE(h.escs[0].online);
  EXPECT_FALSE(h.escs_online);
}

TEST_F(BusHealthStageTest, AnEscNodeReportingErrorIsUnhealthy) {
  hear_all(1000 * kMs);
  dronecan::NodeStatus error;
  error.health = dronecan::NodeStatus::kHealthError;
  nodes.update(cfg.can.esc_node_ids[3], error, 1000 * kMs);
  const BusHealth& h = at(1001 * kMs);
  EXPECT_TRUE(h.escs_online);
  EXPECT_FALSE(h.escs_healthy);
}

TEST_F(BusHealthStageTest, ErrorCountsGrowingFasterThanTheLimitAreUnhealthyUntilAQuietWindow) {
  const std::uint32_t limit = cfg.can.esc_max_error_increase;
  std::int64_t t = 1000 * kMs;
  hear_all(t, 0);
  ASSERT_TRUE(at(t).escs_healthy);  // the first window starts here with the base at 0
  hear_all(t + 500 * kMs, limit);
  EXPECT_TRUE(at(t + 500 * kMs).escs_healthy) << "growth up to the limit within a window is allowed";
  hear_all(t + 600 * kMs, limit + 1);
  EXPECT_FALSE(at(t + 600 * kMs).escs_healthy) << "past the limit within the window";
  // The next window starts at +1 s with the base at the current count; no growth in it.
  EXPECT_FALSE(at(t + 1000 * kMs).escs_healthy) << "the window that grew is judged as it ends";
  hear_all(t + 1500 * kMs, limit + 1);
  EXPECT_FALSE(at(t + 1500 * kMs).escs_healthy) << "unhealthy stays until a quiet window ends";
  EXPECT_TRUE(at(t + 2000 * kMs).escs_healthy) << "a whole window without growth";
}

}  // namespace
}  // namespace lfc::lfcd
