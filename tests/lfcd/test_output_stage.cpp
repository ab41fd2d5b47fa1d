// OutputStage: what the CAN interface sends, decided by hand on the shipped configuration.
#include "threads/can_interface/output_stage.hpp"

#include "lfc/can/dronecan/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace lfc::lfcd {
namespace {

constexpr std::int64_t kMs = 1'000'000;
using Send = OutputDecision::Send;

DaemonConfig shipped(OutputMode mode) {
  DaemonConfig c = DaemonConfig::load(std::string(LFC_SOURCE_DIR) + "/config/lfcd.yaml");
  c.output_mode = mode;
  return c;
}

AttitudeCommand flying(double thrust_fraction) {
  AttitudeCommand c;
  c.armed = true;
  c.thrust_fraction = thrust_fraction;
  return c;
}

TEST(OutputStage, StopsWithoutACommandWhenDisarmedKilledOrShuttingDown) {
  const DaemonConfig cfg = shipped(OutputMode::kAttitude);
  OutputStage stage(cfg);
  std::int64_t now = 1000 * kMs;
  OutputInputs in;
  EXPECT_EQ(stage.step(in, now += kMs).send, Send::kStop) << "no command yet";
  AttitudeCommand c = flying(0.4);
  in.command = &c;
  EXPECT_EQ(stage.step(in, now += kMs).send, Send::kAttitudeSetpoint);
  in.override.kill = true;
  EXPECT_EQ(stage.step(in, now += kMs).send, Send::kStop) << "kill";
  in.override.kill = false;
  in.override.shutdown = true;
  EXPECT_EQ(stage.step(in, now += kMs).send, Send::kStop) << "shutdown";
  in.override.shutdown = false;
  c.armed = false;
  EXPECT_EQ(stage.step(in, now += kMs).send, Send::kStop) << "disarmed";
}

TEST(OutputStage, AttitudeModeSendsTheSetpointInNedFrdWithTheThrustFraction) {
  const DaemonConfig cfg = shipped(OutputMode::kAttitude);
  OutputStage stage(cfg);
  AttitudeCommand c = flying(0.4);
  c.roll_rad = 0.1;
  c.pitch_rad = 0.2;
  c.yaw_rad = 0.0;  // east
  OutputInputs in;
  in.command = &c;
  const OutputDecision& d = stage.step(in, 1000 * kMs);
  ASSERT_EQ(d.send, Send::kAttitudeSetpoint);
  EXPECT_TRUE(d.setpoint.armed);
  EXPECT_FLOAT_EQ(d.setpoint.roll, 0.1F);
  EXPECT_FLOAT_EQ(d.setpoint.pitch, -0.2F);
  EXPECT_FLOAT_EQ(d.setpoint.yaw, static_cast<float>(std::numbers::pi / 2.0)) << "east is 90 deg from north";
  EXPECT_FLOAT_EQ(d.setpoint.thrust, 0.4F);
  c.idle = true;
  EXPECT_FLOAT_EQ(stage.step(in, 1001 * kMs).setpoint.thrust, static_cast<float>(cfg.can.idle_command))
      << "on the ground the thrust is the idle command";
}

TEST(OutputStage, MotorsModeOnTheGroundGivesEveryEscTheIdleCommand) {
  const DaemonConfig cfg = shipped(OutputMode::kMotors);
  OutputStage stage(cfg);
  AttitudeCommand c = flying(0.0);
  c.idle = true;
  OutputInputs in;
  in.command = &c;
  const OutputDecision& d = stage.step(in, 1000 * kMs);
  ASSERT_EQ(d.send, Send::kRawCommand);
  ASSERT_EQ(d.raw_count, cfg.can.esc_node_ids.size());
  for (std::size_t i = 0; i < d.raw_count; ++i) {
    EXPECT_EQ(d.raw[i], static_cast<std::int16_t>(std::lround(cfg.can.idle_command * 8191.0)));
  }
}

TEST(OutputStage, MotorsModeOnTheCommandedAttitudeGivesEqualMotorsAndATiltErrorDoesNot) {
  const DaemonConfig cfg = shipped(OutputMode::kMotors);
  OutputStage stage(cfg);
  // The AHRS reports nose east, level (NED/FRD), which is the identity in ENU/FLU.
  dronecan::AhrsSolution ahrs;
  const double s = std::sin(std::numbers::pi / 4.0), co = std::cos(std::numbers::pi / 4.0);
  ahrs.orientation_xyzw = {0.0F, 0.0F, static_cast<float>(s), static_cast<float>(co)};
  ASSERT_NEAR(std::abs(dronecan::attitude_enu_flu(ahrs)[0]), 1.0, 1e-6) << "precondition: level, heading east";
  AttitudeCommand c = flying(0.5);
  c.thrust_N = cfg.vehicle.hover_thrust_N();
  OutputInputs in;
  in.command = &c;
  in.ahrs = &ahrs;
  const OutputDecision& level = stage.step(in, 1000 * kMs);
  ASSERT_EQ(level.send, Send::kRawCommand);
  ASSERT_EQ(level.raw_count, 4u);
  EXPECT_GT(level.raw[0], 0);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_NEAR(level.raw[i], level.raw[0], 1);
  // Commanded 10 deg of roll: the attitude loop asks for a torque, the motors differ.
  c.q_WB_des = arrq(Eigen::Quaterniond(Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX())));
  const OutputDecision& tilt = stage.step(in, 1003 * kMs);
  int spread = 0;
  for (std::size_t i = 1; i < 4; ++i) spread = std::max(spread, std::abs(tilt.raw[i] - tilt.raw[0]));
  EXPECT_GT(spread, 10);
}

}  // namespace
}  // namespace lfc::lfcd
