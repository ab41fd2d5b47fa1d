// OutputStage: what the CAN interface sends, decided by hand on the shipped configuration.
#include "threads/can_interface/output_stage.hpp"

#include "lfc/lfcd/daemon_config.hpp"

#include "lfc/can/dronecan/frames.hpp"
#include "source_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

/// The motors one raw command each; their spread (max - min).
int spread(const OutputDecision& d) {
  int lo = d.raw[0], hi = d.raw[0];
  for (std::size_t i = 1; i < d.raw_count; ++i) {
    lo = std::min<int>(lo, d.raw[i]);
    hi = std::max<int>(hi, d.raw[i]);
  }
  return hi - lo;
}

TEST(OutputStage, MotorsModeWithoutAFreshAhrsFliesOnTheMocapOrientation) {
  const DaemonConfig cfg = shipped(OutputMode::kMotors);
  AttitudeCommand c = flying(0.5);
  c.thrust_N = cfg.vehicle.hover_thrust_N();  // commanded: level (identity)
  OutputInputs in;
  in.command = &c;  // no ahrs: the shell passes none when it is stale
  // Mocap says level: the attitude loop sees no error, the motors are equal.
  {
    OutputStage stage(cfg);
    c.mocap_capture_ns = 990 * kMs;
    c.q_WB_mocap = kIdentityQuat;
    const OutputDecision& d = stage.step(in, 1000 * kMs);
    ASSERT_EQ(d.send, Send::kRawCommand);
    EXPECT_EQ(d.attitude_source, AttitudeSource::kMocap);
    EXPECT_LE(spread(d), 1);
  }
  // Mocap says rolled 10 deg: the loop corrects, the motors differ; the source is mocap's.
  OutputStage stage(cfg);
  c.q_WB_mocap = arrq(Eigen::Quaterniond(Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX())));
  const OutputDecision& tilted = stage.step(in, 1000 * kMs);
  EXPECT_EQ(tilted.attitude_source, AttitudeSource::kMocap);
  EXPECT_GT(spread(tilted), 10);
  // No mocap sample either (nothing at the head of the chain): no attitude source.
  c.mocap_capture_ns = 0;
  EXPECT_EQ(stage.step(in, 1003 * kMs).attitude_source, AttitudeSource::kNone);
}

TEST(OutputStage, MotorsModeWithAFreshAhrsFliesOnIt) {
  const DaemonConfig cfg = shipped(OutputMode::kMotors);
  OutputStage stage(cfg);
  dronecan::AhrsSolution ahrs;  // nose east, level: identity in ENU/FLU
  const double s = std::sin(std::numbers::pi / 4.0), co = std::cos(std::numbers::pi / 4.0);
  ahrs.orientation_xyzw = {0.0F, 0.0F, static_cast<float>(s), static_cast<float>(co)};
  AttitudeCommand c = flying(0.5);
  c.thrust_N = cfg.vehicle.hover_thrust_N();
  c.mocap_capture_ns = 990 * kMs;  // a mocap orientation that disagrees is not used
  c.q_WB_mocap = arrq(Eigen::Quaterniond(Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX())));
  OutputInputs in;
  in.command = &c;
  in.ahrs = &ahrs;
  const OutputDecision& d = stage.step(in, 1000 * kMs);
  EXPECT_EQ(d.attitude_source, AttitudeSource::kAhrs);
  EXPECT_LE(spread(d), 1);
}

TEST(MocapRate, IsTheBodyRateBetweenCaptureStampsHeldBetweenSamplesAndZeroAfterAGap) {
  MocapRate rate;
  const Eigen::Vector3d w(0.5, -1.0, 2.0);  // rad/s in B
  const double dt = 0.01;
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q1 = q0 * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()));
  EXPECT_TRUE(rate.update(q0, 1000 * kMs).isZero()) << "one sample: no rate yet";
  const Eigen::Vector3d got = rate.update(q1, 1010 * kMs);
  EXPECT_TRUE(got.isApprox(w, 1e-9)) << got.transpose();
  EXPECT_TRUE(rate.update(q1, 1010 * kMs).isApprox(w, 1e-9)) << "the same sample again: held";
  // The same rotation the long way round (q and -q are one orientation): the same rate.
  MocapRate flipped;
  (void)flipped.update(q0, 1000 * kMs);
  Eigen::Quaterniond q1n = q1;
  q1n.coeffs() = -q1n.coeffs();
  EXPECT_TRUE(flipped.update(q1n, 1010 * kMs).isApprox(w, 1e-9));
  // Samples 150 ms apart (beyond kMaxGapNs): no rate from them.
  EXPECT_TRUE(rate.update(q0, 1160 * kMs).isZero());
}

}  // namespace
}  // namespace lfc::lfcd
