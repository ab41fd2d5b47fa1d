// Saturated PID, position loop and attitude loop, each alone: signs, saturation, anti-windup,
// limits, NaN rejection, config errors; then the two loops closed on the plant.

#include "lfc/control/attitude_controller.hpp"
#include "lfc/control/position_controller.hpp"
#include "lfc/control/saturated_pid.hpp"
#include "lfc/model/mixer.hpp"
#include "lfc/model/quadrotor.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"
#include "../model/error_of.hpp"
#include "source_dir.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace {

using lfc::Status;
using namespace lfc::control;

const double kNan = std::numeric_limits<double>::quiet_NaN();

lfc::model::VehicleParams vehicle() { return lfc::model::VehicleParams::load("ardrone2"); }

struct Gains {
  PositionConfig position;
  AttitudeConfig attitude;
};

Gains default_gains() {
  const auto s = lfc::config::Section::load_file(std::string(LFC_SOURCE_DIR) + "/config/gains/default.yaml");
  return {PositionConfig::from_section(s.section("position")), AttitudeConfig::from_section(s.section("attitude"))};
}

using lfc::test::error_of;

PidConfig pid_config() {
  PidConfig c;
  c.kp = Eigen::Vector3d::Constant(2.0);
  c.ki = Eigen::Vector3d::Constant(1.0);
  c.kd = Eigen::Vector3d::Constant(0.5);
  c.p_limit = Eigen::Vector3d::Constant(3.0);
  c.i_limit = Eigen::Vector3d::Constant(0.5);
  c.d_limit = Eigen::Vector3d::Constant(1.0);
  c.out_limit = Eigen::Vector3d::Constant(4.0);
  return c;
}

TEST(SaturatedPid, EachTermIsSaturated) {
  SaturatedPid3 pid(pid_config());
  const Eigen::Vector3d e(10.0, -0.1, 0.0);
  const Eigen::Vector3d ed(10.0, 0.0, -10.0);
  pid.update(e, ed, 0.01);
  EXPECT_DOUBLE_EQ(pid.state().p_term.x(), 3.0);   // 2 x 10 capped at 3
  EXPECT_DOUBLE_EQ(pid.state().p_term.y(), -0.2);  // linear
  EXPECT_DOUBLE_EQ(pid.state().d_term.x(), 1.0);
  EXPECT_DOUBLE_EQ(pid.state().d_term.z(), -1.0);
  EXPECT_DOUBLE_EQ(pid.state().output.x(), 4.0);  // 3 + 0.1 + 1 capped at 4
  EXPECT_EQ(pid.state().saturated.x(), 1.0);
}

TEST(SaturatedPid, IntegralIsClampedAndDoesNotWindUpWhileSaturated) {
  SaturatedPid3 pid(pid_config());
  // x: saturated output in the error's direction: no integration at all.
  // y: small error, unsaturated: integrates up to its limit 0.5.
  for (int i = 0; i < 1000; ++i) pid.update(Eigen::Vector3d(10.0, 0.1, 0.0), Eigen::Vector3d(10.0, 0.0, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(pid.state().integral.x(), 0.0);
  EXPECT_DOUBLE_EQ(pid.state().i_term.y(), 0.5);
  // When the error reverses, the integral unwinds at once instead of after a long overshoot.
  pid.update(Eigen::Vector3d(-0.1, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.1);
  EXPECT_LT(pid.state().output.x(), 0.0);
}

TEST(SaturatedPid, IntegratesOnlyInsideTheZone) {
  PidConfig c = pid_config();
  c.i_zone = Eigen::Vector3d::Constant(0.5);
  SaturatedPid3 pid(c);
  pid.update(Eigen::Vector3d(0.6, 0.4, -0.6), Eigen::Vector3d::Zero(), 0.1);
  EXPECT_DOUBLE_EQ(pid.state().integral.x(), 0.0);
  EXPECT_DOUBLE_EQ(pid.state().integral.y(), 0.04);
  EXPECT_DOUBLE_EQ(pid.state().integral.z(), 0.0);
}

TEST(SaturatedPid, FrozenAxisDoesNotIntegrate) {
  SaturatedPid3 pid(pid_config());
  pid.update(Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(pid.state().integral.x(), 0.0);
  EXPECT_DOUBLE_EQ(pid.state().integral.y(), 0.01);
}

TEST(PositionController, ZeroErrorGivesHoverThrustLevel) {
  const auto v = vehicle();
  PositionController pc(default_gains().position, v);
  PositionSetpoint sp;
  sp.pos_W_m = {1, 2, 3};
  ASSERT_EQ(pc.update(sp, sp.pos_W_m, Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_NEAR(pc.output().thrust_N, v.mass_kg * lfc::model::kGravity_mps2, 1e-12);
  EXPECT_NEAR(pc.output().q_WB_desired.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(PositionController, SignsInEnuFlu) {
  const auto v = vehicle();
  PositionController pc(default_gains().position, v);
  PositionSetpoint sp;
  // Reference ahead in +x: tilt the thrust toward +x, i.e. positive pitch about +y (FLU).
  sp.pos_W_m = {0.2, 0, 0};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_GT(pc.output().pitch_desired_rad, 0.0);
  EXPECT_NEAR(pc.output().roll_desired_rad, 0.0, 1e-12);
  EXPECT_GT(pc.output().u_p_W_mps2.x(), 0.0);
  // Reference in +y: thrust toward +y, negative roll about +x.
  pc.reset();
  sp.pos_W_m = {0, 0.2, 0};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_LT(pc.output().roll_desired_rad, 0.0);
  // Reference above: more thrust than the weight.
  pc.reset();
  sp.pos_W_m = {0, 0, 0.2};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_GT(pc.output().thrust_N, v.mass_kg * lfc::model::kGravity_mps2);
}

TEST(PositionController, TiltAndThrustLimits) {
  const auto v = vehicle();
  const Gains g = default_gains();
  PositionController pc(g.position, v);
  PositionSetpoint sp;
  sp.pos_W_m = {100, -100, 0};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  const Eigen::Vector3d z_B = pc.output().q_WB_desired * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(z_B.z()) * 180.0 / std::numbers::pi, g.position.max_tilt_deg, 1e-9);
  EXPECT_TRUE(pc.output().tilt_limited);
  const double after_first = pc.pid_state().integral.x();
  for (int i = 0; i < 100; ++i) ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_EQ(pc.pid_state().integral.x(), after_first);  // tilt-limited: no windup
  pc.reset();
  sp.pos_W_m = {0, 0, 100};
  sp.acc_W_mps2 = {0, 0, 100};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  EXPECT_NEAR(pc.output().thrust_N, g.position.max_thrust_ratio * 4.0 * v.max_motor_thrust_N(), 1e-9);
  EXPECT_TRUE(pc.output().thrust_limited);
}

TEST(PositionController, NanInputsAreRejectedAndOutputHeld) {
  const auto v = vehicle();
  PositionController pc(default_gains().position, v);
  PositionSetpoint sp;
  sp.pos_W_m = {0.1, 0, 0};
  ASSERT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01), Status::ok);
  const PositionOutput before = pc.output();
  // Every single NaN input, one at a time.
  for (int which = 0; which < 14; ++which) {
    PositionSetpoint bad = sp;
    Eigen::Vector3d pos = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel = Eigen::Vector3d::Zero();
    if (which < 3) bad.pos_W_m[which] = kNan;
    else if (which < 6) bad.vel_W_mps[which - 3] = kNan;
    else if (which < 9) bad.acc_W_mps2[which - 6] = kNan;
    else if (which == 9) bad.yaw_rad = kNan;
    else if (which < 12) pos[which - 10] = std::numeric_limits<double>::infinity();
    else vel[which - 12] = kNan;
    EXPECT_EQ(pc.update(bad, pos, vel, 0.01), Status::nonfinite_input) << "input " << which;
    EXPECT_EQ(pc.output().thrust_N, before.thrust_N) << "input " << which;
    EXPECT_TRUE(pc.output().q_WB_desired.coeffs().allFinite());
  }
  EXPECT_EQ(pc.update(sp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kNan), Status::bad_dt);
}

TEST(PositionController, BadConfigNamesKeyAndRange) {
  PositionConfig c = default_gains().position;
  c.max_tilt_deg = 80;
  EXPECT_EQ(error_of([&] { PositionController pc(c, vehicle()); }),
            "position_controller: max_tilt_deg: 80 is out of range [1, 60]");
  c = default_gains().position;
  c.pid.kp.y() = -1;
  EXPECT_EQ(error_of([&] { PositionController pc(c, vehicle()); }),
            "position_controller: kp: y = -1 is out of range [0, 100]");
}

const std::string kPid = "{kp: [1, 1, 1], ki: [0, 0, 0], kd: [1, 1, 1], out_limit: [5, 5, 5]}";

PositionConfig load_position(const std::string& keys) {
  return PositionConfig::from_section(lfc::config::Section::load_string("pid: " + kPid + "\n" + keys, "g.yaml"));
}

AttitudeConfig load_attitude(const std::string& keys) {
  return AttitudeConfig::from_section(
      lfc::config::Section::load_string("attitude: " + kPid + "\nrate: " + kPid + "\n" + keys, "g.yaml"));
}

// Loading (through `load`, which takes "key: value") and validate() against a Checker named
// `component` refuse each key of `Config`'s table outside its range.
template <typename Config, typename Load>
void expect_each_key_refused(Load load, const Config& valid, const std::string& component) {
  lfc::test::expect_loading_refuses_each_key(Config::number_keys(),
                                             [&](const std::string& k, const std::string& v) { (void)load(k + ": " + v); });
  lfc::test::expect_validation_refuses_each_key(
      Config::number_keys(), valid, [&](const Config& c) { c.validate(lfc::Checker(component)); }, component + ": ");
}

TEST(PositionConfig, EveryNumberKeyIsReadIntoItsMember) {
  const lfc::test::KeyValues want = {
      {"max_tilt_deg", 25}, {"min_thrust_ratio", 0.1}, {"max_thrust_ratio", 0.8}, {"min_vertical_accel_mps2", -3}};
  lfc::test::expect_members(load_position(lfc::test::yaml_lines(want)), PositionConfig::number_keys(), want);
}

TEST(PositionConfig, LoadingAndValidateRefuseEachTableKeyOutsideItsRange) {
  expect_each_key_refused(load_position, default_gains().position, "position_controller");
  EXPECT_EQ(error_of([] { (void)load_position("min_thrust_ratio: 0.4\nmax_thrust_ratio: 0.3\n"); }),
            "g.yaml:3: max_thrust_ratio: must be at least min_thrust_ratio (0.4)");
}

TEST(AttitudeConfig, EveryNumberKeyIsReadIntoItsMember) {
  const lfc::test::KeyValues want = {{"rate_d_cutoff_hz", 55}};
  lfc::test::expect_members(load_attitude(lfc::test::yaml_lines(want)), AttitudeConfig::number_keys(), want);
}

TEST(AttitudeConfig, LoadingAndValidateRefuseEachTableKeyOutsideItsRange) {
  expect_each_key_refused(load_attitude, default_gains().attitude, "attitude_controller");
}

TEST(AttitudeController, TorqueSignsAndRateDamping) {
  const auto v = vehicle();
  AttitudeController ac(default_gains().attitude, v);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  ASSERT_EQ(ac.update(level, Eigen::Vector3d::Zero(), rolled, 0.002), Status::ok);
  EXPECT_GT(ac.torque_B_Nm().x(), 0.0);
  EXPECT_NEAR(ac.torque_B_Nm().y(), 0.0, 1e-12);
  ac.reset();
  ASSERT_EQ(ac.update(level, Eigen::Vector3d(0, 0, 1.0), level, 0.002), Status::ok);
  EXPECT_LT(ac.torque_B_Nm().z(), 0.0);  // spinning +z: brake
  // Large errors saturate the rate setpoint.
  ac.reset();
  const Eigen::Quaterniond flipped(Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitY()));
  ASSERT_EQ(ac.update(level, Eigen::Vector3d::Zero(), flipped, 0.002), Status::ok);
  EXPECT_DOUBLE_EQ(ac.state().rate_sp_B_radps.y(), default_gains().attitude.max_rate_radps.y());
}

TEST(AttitudeController, NanInputsAreRejectedAndTorqueHeld) {
  AttitudeController ac(default_gains().attitude, vehicle());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  ASSERT_EQ(ac.update(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), q, 0.002), Status::ok);
  const Eigen::Vector3d before = ac.torque_B_Nm();
  Eigen::Quaterniond bad = q;
  bad.x() = kNan;
  EXPECT_EQ(ac.update(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), bad, 0.002), Status::nonfinite_input);
  EXPECT_EQ(ac.update(bad, Eigen::Vector3d::Zero(), q, 0.002), Status::nonfinite_input);
  EXPECT_EQ(ac.update(q, Eigen::Vector3d(0, kNan, 0), q, 0.002), Status::nonfinite_input);
  EXPECT_EQ(ac.torque_B_Nm(), before);
}

TEST(ClosedLoop, ReachesASetpointOneMetreAway) {
  // GIVEN hover at the origin, WHEN the setpoint moves 1 m in x and 0.5 m up,
  // THEN the two loops bring the vehicle there, within 1 cm after 8 s, without excess tilt.
  const auto v = vehicle();
  const Gains g = default_gains();
  lfc::model::Quadrotor plant(v);
  plant.reset_hover({0, 0, 1});
  lfc::model::Mixer mixer(v);
  PositionController pc(g.position, v);
  AttitudeController ac(g.attitude, v);
  PositionSetpoint sp;
  sp.pos_W_m = {1.0, 0.0, 1.5};
  lfc::model::MixerOutput mix;
  double max_tilt = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto& x = plant.state();
    if (k % 5 == 0) {
      ASSERT_EQ(pc.update(sp, x.pos_W_m, x.vel_W_mps, 0.01), Status::ok);
    }
    ASSERT_EQ(ac.update(x.q_WB, x.omega_B_radps, pc.output().q_WB_desired, 0.002), Status::ok);
    ASSERT_EQ(mixer.mix(pc.output().thrust_N, ac.torque_B_Nm(), mix), Status::ok);
    ASSERT_EQ(plant.step(mix.command, 0.002), Status::ok);
    max_tilt = std::max(max_tilt, std::acos((x.q_WB * Eigen::Vector3d::UnitZ()).z()));
  }
  EXPECT_LT((plant.state().pos_W_m - sp.pos_W_m).norm(), 0.01);
  EXPECT_LE(max_tilt * 180.0 / std::numbers::pi, g.position.max_tilt_deg + 2.0);
}

}  // namespace
