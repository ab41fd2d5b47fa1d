#include "lfc/model/vehicle.hpp"

#include "lfc/model/check.hpp"

#include <cmath>

namespace lfc::model {
namespace {

void check_all(const VehicleParams& v, const Checker& c) {
  c.numbers(v, VehicleParams::number_keys());
  c.range("inertia_kgm2", v.inertia_kgm2, 1e-7, 10.0);
  // The rules between keys.
  c.require(v.body_radius_m >= v.arm_length_m, "body_radius_m",
            "must be at least arm_length_m (" + config::format_number(v.arm_length_m) + ")");
  c.require(v.motor_min_speed_radps <= 0.5 * v.motor_max_speed_radps, "motor_min_speed_radps",
            "must be at most half motor_max_speed_radps (" + config::format_number(v.motor_max_speed_radps) + ")");
  const double max_total = 4.0 * v.thrust_coeff_N_per_radps2 * v.motor_max_speed_radps * v.motor_max_speed_radps;
  c.require(max_total > 1.2 * v.hover_thrust_N(), "motor_max_speed_radps",
            "the four motors give " + std::to_string(max_total) + " N at full speed, less than 1.2 x the weight");
}

}  // namespace

const std::array<config::NumberKey<VehicleParams>, 9>& VehicleParams::number_keys() {
  using config::Range;
  constexpr auto kRequired = config::Presence::kRequired;
  using K = config::NumberKey<VehicleParams>;
  static const std::array<K, 9> keys{{
      {"mass_kg", &VehicleParams::mass_kg, Range{0.01, 50.0}, kRequired},
      {"arm_length_m", &VehicleParams::arm_length_m, Range{0.01, 2.0}, kRequired},
      {"body_radius_m", &VehicleParams::body_radius_m, Range{0.01, 3.0}, kRequired},
      {"thrust_coeff_N_per_radps2", &VehicleParams::thrust_coeff_N_per_radps2, Range{1e-12, 1.0}, kRequired},
      {"drag_coeff_Nm_per_radps2", &VehicleParams::drag_coeff_Nm_per_radps2, Range{0.0, 1.0}, kRequired},
      {"motor_time_constant_s", &VehicleParams::motor_time_constant_s, Range{1e-4, 1.0}, kRequired},
      {"motor_min_speed_radps", &VehicleParams::motor_min_speed_radps, Range{0.0, 5e4}, kRequired},
      {"motor_max_speed_radps", &VehicleParams::motor_max_speed_radps, Range{1.0, 1e5}, kRequired},
      {"linear_drag_N_per_mps", &VehicleParams::linear_drag_N_per_mps, Range{0.0, 100.0}},
  }};
  return keys;
}

VehicleParams VehicleParams::from_section(const config::Section& s) {
  VehicleParams v;
  v.name = s.text("name");
  config::read_numbers(s, v, number_keys());
  v.inertia_kgm2 = read_vector3(s, "inertia_kgm2");
  (void)s.choice("frame", {"x"});
  check_all(v, Checker(s));
  s.finish();
  return v;
}

VehicleParams VehicleParams::load(const std::string& name_or_path) {
  const std::string path = config::resolve_named_file(name_or_path, "vehicles", "", "vehicle");
  return from_section(config::Section::load_file(path));
}

void VehicleParams::validate() const { check_all(*this, Checker("vehicle " + name)); }

double VehicleParams::min_motor_thrust_N() const {
  return thrust_coeff_N_per_radps2 * motor_min_speed_radps * motor_min_speed_radps;
}

double VehicleParams::max_motor_thrust_N() const {
  return thrust_coeff_N_per_radps2 * motor_max_speed_radps * motor_max_speed_radps;
}

Eigen::Vector3d VehicleParams::motor_position_B_m(int i) const {
  static constexpr double sx[kMotorCount] = {1.0, -1.0, 1.0, -1.0};
  static constexpr double sy[kMotorCount] = {-1.0, 1.0, 1.0, -1.0};
  const double a = arm_length_m / std::sqrt(2.0);
  return {sx[i] * a, sy[i] * a, 0.0};
}

double VehicleParams::motor_yaw_sign(int i) {
  static constexpr double s[kMotorCount] = {-1.0, -1.0, 1.0, 1.0};
  return s[i];
}

}  // namespace lfc::model
