// PositionStage: the position loop's work, driven by hand on the shipped configuration.
#include "threads/position_loop/position_stage.hpp"

#include "lfc/lfcd/daemon_config.hpp"
#include "source_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class PositionStageTest : public ::testing::Test {
 protected:
  PositionStageTest() : cfg(DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml")), stage(cfg) {}

  /// A reference at `ref` with the vehicle at `at`, its mocap sample 10 ms after the last.
  const AttitudeCommand& step(flight::Action action, Arr3 ref, Arr3 at, Arr3 vel = {}) {
    now += 10 * kMs;
    ReferenceState r;
    r.action = action;
    r.pos_W_m = ref;
    r.mocap.pos_W_m = at;
    r.mocap.vel_W_mps = vel;
    r.mocap.receive_ns = now - 2 * kMs;
    r.mocap.valid_at_ns = now - 2 * kMs;
    r.generated_ns = now - 1 * kMs;
    return stage.step(r, now);
  }

  DaemonConfig cfg;
  PositionStage stage;
  std::int64_t now = 1000 * kMs;
};

TEST_F(PositionStageTest, OnTheReferenceItCommandsHoverThrustLevel) {
  const AttitudeCommand& c = step(flight::Action::kTrack, {0, 0, 1.2}, {0, 0, 1.2});
  EXPECT_TRUE(c.armed);
  EXPECT_FALSE(c.idle);
  EXPECT_NEAR(c.thrust_N, cfg.vehicle.hover_thrust_N(), 1e-6 * cfg.vehicle.hover_thrust_N());
  EXPECT_NEAR(c.roll_rad, 0.0, 1e-9);
  EXPECT_NEAR(c.pitch_rad, 0.0, 1e-9);
  EXPECT_NEAR(c.thrust_fraction, cfg.vehicle.hover_thrust_N() / (4.0 * cfg.vehicle.max_motor_thrust_N()), 1e-9);
  EXPECT_EQ(c.mocap_receive_ns, now - 2 * kMs) << "the chain's stamps travel with the command";
  EXPECT_EQ(c.reference_generated_ns, now - 1 * kMs);
  EXPECT_EQ(c.stamp_ns, now);
}

TEST_F(PositionStageTest, AReferenceToPlusXTiltsTowardPlusXAndTheEulerAnglesMatchTheQuaternion) {
  const AttitudeCommand& c = step(flight::Action::kTrack, {1.0, 0, 1.2}, {0, 0, 1.2});
  // ENU/FLU: accelerating toward +x pitches the nose down, which is a positive pitch about y.
  EXPECT_GT(c.pitch_rad, 0.0);
  EXPECT_NEAR(c.roll_rad, 0.0, 1e-9);
  const Eigen::Quaterniond q = eigq(c.q_WB_des);
  const Eigen::Quaterniond from_euler = Eigen::AngleAxisd(c.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(c.pitch_rad, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(c.roll_rad, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(std::abs(q.dot(from_euler)), 1.0, 1e-9);
  EXPECT_GT(c.force_W_N[0], 0.0);
}

TEST_F(PositionStageTest, SequenceNumbersIncreaseByOnePerStep) {
  const std::uint64_t a = step(flight::Action::kTrack, {0, 0, 1}, {0, 0, 1}).seq;
  const std::uint64_t b = step(flight::Action::kTrack, {0, 0, 1}, {0, 0, 1}).seq;
  const std::uint64_t c = step(flight::Action::kMotorsOff, {0, 0, 0}, {0, 0, 0}).seq;
  EXPECT_EQ(b, a + 1);
  EXPECT_EQ(c, b + 1);
}

TEST_F(PositionStageTest, MotorsOffIsAnExplicitStopAndIdleIsArmedOnTheGround) {
  const AttitudeCommand& off = step(flight::Action::kMotorsOff, {0, 0, 1}, {0, 0, 0});
  EXPECT_FALSE(off.armed);
  EXPECT_DOUBLE_EQ(off.thrust_fraction, 0.0);
  const AttitudeCommand& idle = step(flight::Action::kIdle, {0, 0, 0}, {0, 0, 0});
  EXPECT_TRUE(idle.armed);
  EXPECT_TRUE(idle.idle);
  EXPECT_DOUBLE_EQ(idle.thrust_N, 0.0);
}

TEST_F(PositionStageTest, LevelDescentIsLevelAtTheHeldYawAndBelowHoverWhileSinking) {
  for (int i = 0; i < 100; ++i) step(flight::Action::kTrack, {0, 0, 1.2}, {0, 0, 1.2});
  const double hover = stage.hover_thrust_N();
  EXPECT_NEAR(hover, cfg.vehicle.hover_thrust_N(), 0.01 * cfg.vehicle.hover_thrust_N());
  const AttitudeCommand& c = step(flight::Action::kLevelDescend, {0, 0, 1.2}, {0, 0, 1.2});
  EXPECT_TRUE(c.armed);
  EXPECT_NEAR(c.roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(c.pitch_rad, 0.0, 1e-12);
  EXPECT_NEAR(c.yaw_rad, cfg.reference.yaw_rad, 1e-12);
  EXPECT_LT(c.thrust_N, hover) << "a descent from rest starts below the hover estimate";
  EXPECT_GE(c.thrust_N, cfg.descent.min_thrust_ratio * hover - 1e-9);
}

TEST_F(PositionStageTest, HoverEstimateFollowsTheVerticalThrustWithItsTimeConstant) {
  // The vehicle 0.2 m below the reference: more thrust than hover, so the estimate rises, by at
  // most dt / hover_filter_s of the gap per step.
  const double before = stage.hover_thrust_N();
  const AttitudeCommand& c = step(flight::Action::kTrack, {0, 0, 1.2}, {0, 0, 1.0});
  const double after = stage.hover_thrust_N();
  ASSERT_GT(c.force_W_N[2], before);
  EXPECT_GT(after, before);
  EXPECT_NEAR(after - before, (c.force_W_N[2] - before) * (0.01 / cfg.reference.hover_filter_s), 1e-6);
}

}  // namespace
}  // namespace lfc::lfcd
