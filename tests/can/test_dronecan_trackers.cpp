// Node and ESC liveness trackers; ENU/FLU <-> NED/FRD conversions at the DroneCAN boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lfc/can/dronecan/frames.hpp"
#include "lfc/can/dronecan/trackers.hpp"

namespace dc = lfc::dronecan;

namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(NodeTracker, NodeIsOfflineAfterThreeSecondsOfSilence) {
  dc::NodeTracker t;
  dc::NodeStatus s;
  s.uptime_sec = 5;
  t.update(42, s, 1'000 * kMs);
  EXPECT_TRUE(t.online(42, 1'000 * kMs));
  EXPECT_TRUE(t.online(42, 4'000 * kMs));
  EXPECT_FALSE(t.online(42, 4'001 * kMs));
  EXPECT_FALSE(t.online(43, 1'000 * kMs));
  EXPECT_EQ(t.entry(42).status.uptime_sec, 5u);
  EXPECT_EQ(t.online_count(2'000 * kMs), 1u);
  t.update(0, s, 0);    // anonymous / invalid IDs are ignored
  t.update(200, s, 0);
  EXPECT_FALSE(t.entry(0).seen);
  EXPECT_FALSE(t.entry(200).seen);
}

TEST(EscStatusTracker, EscIsOfflineAfter1200ms) {
  dc::EscStatusTracker t;
  for (std::uint8_t i = 0; i < 4; ++i) {
    dc::EscStatus s;
    s.esc_index = i;
    s.rpm = 1000 * i;
    t.update(static_cast<std::uint8_t>(20 + i), s, 0);
  }
  EXPECT_TRUE(t.all_online(4, 1'200 * kMs));
  EXPECT_FALSE(t.all_online(5, 0));
  EXPECT_FALSE(t.online(2, 1'201 * kMs));
  EXPECT_EQ(t.entry(3).status.rpm, 3000);
  EXPECT_EQ(t.entry(3).src, 23);
  EXPECT_FALSE(t.entry(99).seen);
  EXPECT_FALSE(t.all_online(33, 0));
}

TEST(Frames, LevelNorthFacingNedAttitudeIsYaw90InEnu) {
  const lfc::Quat q = dc::quat_ned_frd_to_enu_flu({1, 0, 0, 0});  // w x y z
  const double s = std::numbers::sqrt2 / 2;
  EXPECT_NEAR(q[1], 0, 1e-12);
  EXPECT_NEAR(q[2], 0, 1e-12);
  EXPECT_NEAR(q[3], s, 1e-12);
  EXPECT_NEAR(q[0], s, 1e-12);
}

TEST(Frames, EastFacingNedYawIsEnuIdentity) {
  // NED yaw +90 deg (facing east) about z down.
  const double s = std::numbers::sqrt2 / 2;
  const lfc::Quat q = dc::quat_ned_frd_to_enu_flu({s, 0, 0, s});
  EXPECT_NEAR(q[0], 1.0, 1e-12);
}

TEST(Frames, AhrsWireOrderIsReadAndWrittenOnlyAtTheCodec) {
  // An ahrs.Solution facing east, level: x y z w on the wire; lfc's identity in ENU/FLU.
  const double s = std::numbers::sqrt2 / 2;
  dc::AhrsSolution m;
  m.orientation_xyzw = {0.0F, 0.0F, static_cast<float>(s), static_cast<float>(s)};
  const lfc::Quat q = dc::attitude_enu_flu(m);
  EXPECT_NEAR(q[0], 1.0, 1e-6);
  // Written back from a yaw of 90 deg in ENU (facing north): NED identity, w last on the wire.
  dc::set_attitude_ned_frd(m, {s, 0, 0, s});
  EXPECT_NEAR(m.orientation_xyzw[3], 1.0F, 1e-6F);
  EXPECT_NEAR(m.orientation_xyzw[2], 0.0F, 1e-6F);
}

TEST(Frames, BodyVectorsFlipYAndZ) {
  const auto v = dc::vec_frd_to_flu({1, 2, 3});
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], -2);
  EXPECT_EQ(v[2], -3);
}

TEST(Frames, AttitudeSetpointFromEnuFlu) {
  const auto sp = dc::attitude_setpoint_from_enu_flu(true, 0.1, 0.2, 0.0, dc::AttitudeSetpoint::kYawModeAngle, 0.5);
  EXPECT_TRUE(sp.armed);
  EXPECT_FLOAT_EQ(sp.roll, 0.1F);
  EXPECT_FLOAT_EQ(sp.pitch, -0.2F);
  EXPECT_FLOAT_EQ(sp.yaw, static_cast<float>(std::numbers::pi / 2));
  EXPECT_FLOAT_EQ(sp.thrust, 0.5F);
  const auto r = dc::attitude_setpoint_from_enu_flu(true, 0, 0, 0.3, dc::AttitudeSetpoint::kYawModeRate, 2.0);
  EXPECT_FLOAT_EQ(r.yaw, -0.3F);
  EXPECT_FLOAT_EQ(r.thrust, 1.0F);  // clamped
  const auto off = dc::attitude_setpoint_from_enu_flu(false, 0.1, 0.1, 0.1, 0, 0.7);
  EXPECT_FALSE(off.armed);
  EXPECT_EQ(off.thrust, 0.0F);
  const auto nan = dc::attitude_setpoint_from_enu_flu(true, 0, 0, 0, 0, std::nan(""));
  EXPECT_EQ(nan.thrust, 0.0F);
  // yaw wraps into [-pi, pi]: ENU yaw -pi/2 (facing south) is NED yaw pi.
  const auto south = dc::attitude_setpoint_from_enu_flu(true, 0, 0, -std::numbers::pi / 2, 0, 0.5);
  EXPECT_NEAR(std::fabs(south.yaw), std::numbers::pi, 1e-6);
}

}  // namespace
