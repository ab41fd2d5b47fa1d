// Plant and mixer: hover thrust equals weight, free fall, torque-free rotation keeps the angular
// momentum, mixer priorities under saturation, NaN rejection, vehicle file errors.

#include "lfc/model/mixer.hpp"
#include "lfc/model/quadrotor.hpp"
#include "lfc/model/vehicle.hpp"

#include <gtest/gtest.h>

#include "../common/key_table.hpp"
#include "error_of.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>

namespace {

using lfc::Status;
using lfc::model::Mixer;
using lfc::model::MixerOutput;
using lfc::model::MotorCommand;
using lfc::model::Quadrotor;
using lfc::model::QuadState;
using lfc::model::VehicleParams;

VehicleParams ardrone() { return VehicleParams::load("ardrone2"); }

using lfc::test::error_of;

TEST(Vehicle, BothShippedFilesLoad) {
  const VehicleParams a = ardrone();
  EXPECT_EQ(a.name, "ardrone2");
  EXPECT_GT(a.body_radius_m, a.arm_length_m);
  const VehicleParams q = VehicleParams::load("quad_249g");
  EXPECT_DOUBLE_EQ(q.mass_kg, 0.249);
  EXPECT_DOUBLE_EQ(q.arm_length_m, 0.125);
  EXPECT_NEAR(q.max_motor_thrust_N(), 1.9, 1e-3);
}

TEST(Vehicle, OutOfRangeValueNamesFileLineAndKey) {
  const auto s = lfc::config::Section::load_string(
      "name: v\nframe: x\nmass_kg: -1\ninertia_kgm2: [1e-3, 1e-3, 2e-3]\narm_length_m: 0.1\nbody_radius_m: 0.2\n"
      "thrust_coeff_N_per_radps2: 1e-6\ndrag_coeff_Nm_per_radps2: 1e-8\nmotor_time_constant_s: 0.02\n"
      "motor_min_speed_radps: 0\nmotor_max_speed_radps: 2000\n",
      "v.yaml");
  EXPECT_EQ(error_of([&] { (void)VehicleParams::from_section(s); }), "v.yaml:3: mass_kg: -1 is out of range [0.01, 50]");
}

TEST(Vehicle, InertiaAxisIsNamed) {
  VehicleParams v = ardrone();
  v.inertia_kgm2.z() = 0.0;
  EXPECT_EQ(error_of([&] { v.validate(); }), "vehicle ardrone2: inertia_kgm2: z = 0 is out of range [1e-07, 10]");
}

// Every number key of a vehicle file, each value its own (none is a default).
const lfc::test::KeyValues kVehicleNumbers = {
    {"mass_kg", 0.5},          {"arm_length_m", 0.15},         {"body_radius_m", 0.25},
    {"thrust_coeff_N_per_radps2", 2e-6}, {"drag_coeff_Nm_per_radps2", 3e-8}, {"motor_time_constant_s", 0.03},
    {"motor_min_speed_radps", 100},      {"motor_max_speed_radps", 2000},   {"linear_drag_N_per_mps", 0.07}};

// Every key of a vehicle file, as text.
std::map<std::string, std::string> every_vehicle_key() {
  std::map<std::string, std::string> keys = {{"name", "v"}, {"frame", "x"}, {"inertia_kgm2", "[1e-3, 2e-3, 3e-3]"}};
  for (const auto& [k, v] : kVehicleNumbers) keys[k] = lfc::config::format_number(v);
  return keys;
}
const std::map<std::string, std::string> kEveryVehicleKey = every_vehicle_key();

VehicleParams load_vehicle(const std::map<std::string, std::string>& keys) {
  std::string yaml;
  for (const auto& [k, v] : keys) yaml += k + ": " + v + "\n";
  return VehicleParams::from_section(lfc::config::Section::load_string(yaml, "v.yaml"));
}

TEST(Vehicle, EveryKeyIsReadIntoItsMember) {
  const VehicleParams v = load_vehicle(kEveryVehicleKey);
  EXPECT_EQ(v.name, "v");
  EXPECT_EQ(v.inertia_kgm2, Eigen::Vector3d(1e-3, 2e-3, 3e-3));
  lfc::test::expect_members(v, VehicleParams::number_keys(), kVehicleNumbers);
}

TEST(Vehicle, LoadingAndValidateRefuseEachTableKeyOutsideItsRange) {
  lfc::test::expect_loading_refuses_each_key(VehicleParams::number_keys(), [](const std::string& key, const std::string& v) {
    auto keys = kEveryVehicleKey;
    keys[key] = v;
    (void)load_vehicle(keys);
  });
  lfc::test::expect_validation_refuses_each_key(
      VehicleParams::number_keys(), load_vehicle(kEveryVehicleKey), [](const VehicleParams& v) { v.validate(); },
      "vehicle v: ");
}

TEST(Vehicle, EveryTableKeyButTheDragIsRequired) {
  for (const auto& k : VehicleParams::number_keys()) {
    auto keys = kEveryVehicleKey;
    keys.erase(k.key);
    const std::string e = error_of([&] { (void)load_vehicle(keys); });
    if (std::string(k.key) == "linear_drag_N_per_mps") {
      EXPECT_EQ(e, "(no error)");
    } else {
      EXPECT_EQ(e, std::string("v.yaml:1: ") + k.key + ": required key is missing");
    }
  }
}

TEST(Vehicle, RulesBetweenKeysNameTheKey) {
  auto keys = kEveryVehicleKey;
  keys["body_radius_m"] = "0.1";
  EXPECT_EQ(error_of([&] { (void)load_vehicle(keys); }), "v.yaml:2: body_radius_m: must be at least arm_length_m (0.15)");
  keys = kEveryVehicleKey;
  keys["motor_min_speed_radps"] = "1500";
  EXPECT_EQ(error_of([&] { (void)load_vehicle(keys); }),
            "v.yaml:9: motor_min_speed_radps: must be at most half motor_max_speed_radps (2000)");
}

TEST(Quadrotor, HoverThrustEqualsWeightAndHolds) {
  // GIVEN the vehicle at hover speed, WHEN the hover command is held for 2 s, THEN it stays put.
  const VehicleParams p = ardrone();
  Quadrotor q(p);
  q.reset_hover({0, 0, 1});
  EXPECT_NEAR(q.total_thrust_N(), p.mass_kg * lfc::model::kGravity_mps2, 1e-9);
  Mixer mixer(p);
  MixerOutput out;
  ASSERT_EQ(mixer.mix(p.hover_thrust_N(), Eigen::Vector3d::Zero(), out), Status::ok);
  for (double f : out.thrust_N) EXPECT_NEAR(f, p.hover_thrust_N() / 4.0, 1e-12);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(q.step(out.command, 0.002), Status::ok);
  EXPECT_LT((q.state().pos_W_m - Eigen::Vector3d(0, 0, 1)).norm(), 1e-9);
  EXPECT_LT(q.state().omega_B_radps.norm(), 1e-9);
}

TEST(Quadrotor, FreeFallFollowsGravity) {
  VehicleParams p = ardrone();
  p.linear_drag_N_per_mps = 0.0;
  Quadrotor q(p);
  QuadState s;
  s.pos_W_m = {0, 0, 10};
  q.reset(s);  // motors stopped, minimum speed 0: no thrust
  const MotorCommand off{0, 0, 0, 0};
  for (int i = 0; i < 500; ++i) ASSERT_EQ(q.step(off, 0.002), Status::ok);
  const double t = 1.0;
  EXPECT_NEAR(q.state().pos_W_m.z(), 10.0 - 0.5 * lfc::model::kGravity_mps2 * t * t, 1e-9);
  EXPECT_NEAR(q.state().vel_W_mps.z(), -lfc::model::kGravity_mps2 * t, 1e-9);
  EXPECT_NEAR(q.state().pos_W_m.head<2>().norm(), 0.0, 1e-12);
}

TEST(Quadrotor, TorqueFreeRotationKeepsAngularMomentum) {
  VehicleParams p = ardrone();
  p.linear_drag_N_per_mps = 0.0;
  Quadrotor q(p);
  QuadState s;
  s.omega_B_radps = {3.0, -1.0, 0.5};  // tumbling about a non-principal axis
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  q.reset(s);
  const Eigen::Vector3d L0 = q.angular_momentum_W();
  const double E0 = 0.5 * s.omega_B_radps.dot(p.inertia_kgm2.cwiseProduct(s.omega_B_radps));
  const MotorCommand off{0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(q.step(off, 0.002), Status::ok);
  const Eigen::Vector3d w = q.state().omega_B_radps;
  EXPECT_LT((q.angular_momentum_W() - L0).norm() / L0.norm(), 1e-6);
  EXPECT_NEAR(0.5 * w.dot(p.inertia_kgm2.cwiseProduct(w)), E0, 1e-6 * E0);
  EXPECT_NEAR(q.state().q_WB.norm(), 1.0, 1e-12);
  EXPECT_GT((w - s.omega_B_radps).norm(), 0.1);  // it did precess: the test is not trivial
}

TEST(Quadrotor, MotorLagIsFirstOrder) {
  const VehicleParams p = ardrone();
  Quadrotor q(p);
  q.reset(QuadState{});
  const MotorCommand full{1, 1, 1, 1};
  const int n = static_cast<int>(std::lround(p.motor_time_constant_s / 0.001));
  for (int i = 0; i < n; ++i) ASSERT_EQ(q.step(full, 0.001), Status::ok);
  EXPECT_NEAR(q.state().motor_speed_radps[0] / p.motor_max_speed_radps, 1.0 - std::exp(-1.0), 1e-3);
}

TEST(Quadrotor, NanCommandIsRejectedAndLastCommandHeld) {
  const VehicleParams p = ardrone();
  Quadrotor a(p);
  Quadrotor b(p);
  a.reset_hover({0, 0, 1});
  b.reset_hover({0, 0, 1});
  Mixer mixer(p);
  MixerOutput out;
  ASSERT_EQ(mixer.mix(p.hover_thrust_N() * 1.2, Eigen::Vector3d::Zero(), out), Status::ok);
  ASSERT_EQ(a.step(out.command, 0.002), Status::ok);
  ASSERT_EQ(b.step(out.command, 0.002), Status::ok);
  MotorCommand bad = out.command;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.step(bad, 0.002), Status::nonfinite_input);
  EXPECT_EQ(b.step(out.command, 0.002), Status::ok);
  EXPECT_EQ(a.state().pos_W_m, b.state().pos_W_m);
  EXPECT_TRUE(a.state().pos_W_m.allFinite());
  EXPECT_EQ(a.step(out.command, -1.0), Status::bad_dt);
  EXPECT_EQ(a.step(out.command, std::numeric_limits<double>::infinity()), Status::bad_dt);
}

TEST(Quadrotor, RollTorqueSignsFollowFlu) {
  const VehicleParams p = ardrone();
  Mixer mixer(p);
  MixerOutput out;
  ASSERT_EQ(mixer.mix(p.hover_thrust_N(), Eigen::Vector3d(0.05, 0, 0), out), Status::ok);
  // Motors on the left (+y: 1 rear-left, 2 front-left) push harder for a +x (left side up) torque.
  EXPECT_GT(out.thrust_N[1], out.thrust_N[0]);
  EXPECT_GT(out.thrust_N[2], out.thrust_N[3]);
  Quadrotor q(p);
  q.reset_hover({0, 0, 1});
  for (int i = 0; i < 200; ++i) ASSERT_EQ(q.step(out.command, 0.001), Status::ok);
  EXPECT_GT(q.state().omega_B_radps.x(), 0.0);
  EXPECT_NEAR(q.state().omega_B_radps.y(), 0.0, 1e-9);
}

TEST(Mixer, UnsaturatedRequestIsExact) {
  const VehicleParams p = ardrone();
  Mixer mixer(p);
  MixerOutput out;
  const Eigen::Vector3d tau(0.02, -0.03, 0.002);
  ASSERT_EQ(mixer.mix(5.0, tau, out), Status::ok);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(out.thrust_achieved_N, 5.0, 1e-12);
  EXPECT_LT((out.torque_achieved_B_Nm - tau).norm(), 1e-12);
}

TEST(Mixer, SaturationKeepsRollPitchBeforeThrustAndYaw) {
  const VehicleParams p = ardrone();
  Mixer mixer(p);
  MixerOutput out;
  const double full = 4.0 * p.max_motor_thrust_N();
  // Full thrust plus a roll torque and a large yaw torque: roll/pitch kept, thrust gives way,
  // then yaw.
  const Eigen::Vector3d tau(0.2, 0.0, 0.05);
  ASSERT_EQ(mixer.mix(full, tau, out), Status::ok);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.torque_achieved_B_Nm.x(), 0.2, 1e-9);
  EXPECT_NEAR(out.torque_achieved_B_Nm.y(), 0.0, 1e-9);
  EXPECT_LT(out.thrust_achieved_N, full);
  EXPECT_LT(out.torque_achieved_B_Nm.z(), 0.05);
  for (double c : out.command) {
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
  }
  // An impossible roll torque: direction kept, scaled to the motors' span.
  ASSERT_EQ(mixer.mix(full / 2, Eigen::Vector3d(50.0, 25.0, 0.0), out), Status::ok);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.torque_achieved_B_Nm.y() / out.torque_achieved_B_Nm.x(), 0.5, 1e-9);
}

TEST(Mixer, NanRequestHoldsLastOutput) {
  const VehicleParams p = ardrone();
  Mixer mixer(p);
  MixerOutput good;
  ASSERT_EQ(mixer.mix(4.0, Eigen::Vector3d(0.01, 0, 0), good), Status::ok);
  MixerOutput out;
  EXPECT_EQ(mixer.mix(std::numeric_limits<double>::quiet_NaN(), Eigen::Vector3d::Zero(), out), Status::nonfinite_input);
  EXPECT_EQ(out.command, good.command);
  EXPECT_EQ(mixer.mix(4.0, Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0), out),
            Status::nonfinite_input);
  EXPECT_EQ(out.command, good.command);
}

TEST(Disturbance, GustShapeIsOneMinusCosine) {
  const auto s = lfc::config::Section::load_string(
      "force_W_N: [0.1, 0, 0]\ngust: {force_W_N: [0, 1, 0], start_s: 2, duration_s: 2}\n", "d.yaml");
  const auto d = lfc::model::DisturbanceModel::from_section(s);
  EXPECT_NEAR(d.at(1.0).force_W_N.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.at(3.0).force_W_N.y(), 1.0, 1e-12);
  EXPECT_NEAR(d.at(3.0).force_W_N.x(), 0.1, 1e-12);
  EXPECT_NEAR(d.at(5.0).force_W_N.y(), 0.0, 1e-12);
}

}  // namespace
