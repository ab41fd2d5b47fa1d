#include "lfc/model/vehicle.hpp"

#include "lfc/model/check.hpp"

#include <cmath>

namespace lfc::model {
namespace {

void check_all(const VehicleParams& v, const Checker& c) {
  c.range("mass_kg", v.mass_kg, 0.01, 50.0);
  c.range("inertia_kgm2", v.inertia_kgm2, 1e-7, 10.0);
  c.range("arm_length_m", v.arm_length_m, 0.01, 2.0);
  c.range("body_radius_m", v.body_radius_m, v.arm_length_m, 3.0);
  c.range("thrust_coeff_N_per_radps2", v.thrust_coeff_N_per_radps2, 1e-12, 1.0);
  c.range("drag_coeff_Nm_per_radps2", v.drag_coeff_Nm_per_radps2, 0.0, 1.0);
  c.range("motor_time_constant_s", v.motor_time_constant_s, 1e-4, 1.0);
  c.range("motor_max_speed_radps", v.motor_max_speed_radps, 1.0, 1e5);
  c.range("motor_min_speed_radps", v.motor_min_speed_radps, 0.0, 0.5 * v.motor_max_speed_radps);
  c.range("linear_drag_N_per_mps", v.linear_drag_N_per_mps, 0.0, 100.0);
  const double max_total = 4.0 * v.thrust_coeff_N_per_radps2 * v.motor_max_speed_radps * v.motor_max_speed_radps;
  c.require(max_total > 1.2 * v.hover_thrust_N(), "motor_max_speed_radps",
            "the four motors give " + std::to_string(max_total) + " N at full speed, less than 1.2 x the weight");
}

}  // namespace

VehicleParams VehicleParams::from_section(const config::Section& s) {
  VehicleParams v;
  v.name = s.text("name");
  v.mass_kg = s.number("mass_kg");
  v.inertia_kgm2 = read_vector3(s, "inertia_kgm2");
  v.arm_length_m = s.number("arm_length_m");
  v.body_radius_m = s.number("body_radius_m");
  v.thrust_coeff_N_per_radps2 = s.number("thrust_coeff_N_per_radps2");
  v.drag_coeff_Nm_per_radps2 = s.number("drag_coeff_Nm_per_radps2");
  v.motor_time_constant_s = s.number("motor_time_constant_s");
  v.motor_min_speed_radps = s.number("motor_min_speed_radps");
  v.motor_max_speed_radps = s.number("motor_max_speed_radps");
  v.linear_drag_N_per_mps = s.number("linear_drag_N_per_mps", 0.0, {});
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
