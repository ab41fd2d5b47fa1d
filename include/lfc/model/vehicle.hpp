#pragma once
// lfc::model::VehicleParams: the physical description of a quadrotor, read from
// config/vehicles/<name>.yaml, shared by the plant (Quadrotor), the mixer and the controllers.
//
// Frames: body B is FLU (x forward, y left, z up; thrust along +z_B). The X layout and motor
// order follow PX4's quad-X: 0 front-right (CCW), 1 rear-left (CCW), 2 front-left (CW),
// 3 rear-right (CW), each at arm_length_m from the centre on the diagonals. A rotor spinning CCW
// seen from above pushes the body with a yaw torque of -drag_coeff * w^2 about +z_B.
//
// Rotor model: thrust_i = thrust_coeff * w_i^2, drag torque = drag_coeff * w_i^2, speed
// w_i in [min_speed, max_speed], first-order lag toward the commanded speed. A motor command is
// the fraction c in [0, 1] of the thrust span: w_cmd^2 = w_min^2 + c (w_max^2 - w_min^2), so the
// steady thrust is linear in c.
//
// Not real-time safe to construct (reads YAML, throws); the struct itself is a plain value.

#include "lfc/common/config.hpp"

#include <Eigen/Core>

#include <array>
#include <string>

namespace lfc::model {

inline constexpr int kMotorCount = 4;
inline constexpr double kGravity_mps2 = 9.81;

struct VehicleParams {
  std::string name = "unnamed";
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d::Zero();  ///< diagonal of J in B
  double arm_length_m = 0.0;                               ///< centre to motor axis
  double body_radius_m = 0.0;                              ///< centre to propeller tip (collisions)
  double thrust_coeff_N_per_radps2 = 0.0;
  double drag_coeff_Nm_per_radps2 = 0.0;
  double motor_time_constant_s = 0.0;
  double motor_min_speed_radps = 0.0;
  double motor_max_speed_radps = 0.0;
  double linear_drag_N_per_mps = 0.0;  ///< isotropic translational air drag, force = -k v

  /// The one (key, range) table of the number keys (all required but linear_drag_N_per_mps),
  /// read by from_section and checked by validate().
  static const std::array<config::NumberKey<VehicleParams>, 9>& number_keys();
  /// Reads and validates a vehicle mapping; throws ConfigError naming file, key and range.
  static VehicleParams from_section(const config::Section& s);
  /// Loads config/vehicles/<name>.yaml, or a path. Throws ConfigError.
  static VehicleParams load(const std::string& name_or_path);
  /// Throws ConfigError ("vehicle: mass_kg: ...") on an inconsistent value.
  void validate() const;

  [[nodiscard]] double min_motor_thrust_N() const;
  [[nodiscard]] double max_motor_thrust_N() const;
  /// Position of motor i in B (z = 0).
  [[nodiscard]] Eigen::Vector3d motor_position_B_m(int i) const;
  /// +1 for a CW rotor, -1 for a CCW rotor: the sign of its drag torque about +z_B.
  [[nodiscard]] static double motor_yaw_sign(int i);
  [[nodiscard]] double hover_thrust_N() const { return mass_kg * kGravity_mps2; }
};

}  // namespace lfc::model
