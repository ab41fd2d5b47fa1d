#pragma once
// lfc::control::AttitudeController: the inner layer u_a of the paper (eq. (10)), a cascade of
// two saturated PIDs:
//   attitude: e_R = rotation vector of q_WB^-1 q_des (in B, shortest way) -> rate setpoint
//             omega_sp = sat(PID_att(e_R)), |omega_sp| <= max_rate_radps per axis
//   rate:     u_a = sat(PID_rate(omega_sp - omega_B)) (rad/s^2, derivative on the filtered
//             rate error)
//   torque:   tau_B = J u_a + omega x J omega  (cancels the gyroscopic term of (4))
//
// Units: angles rad, rates rad/s, u_a rad/s^2, torque N m. Frames: B is FLU.
// Config keys (YAML `attitude:` section): attitude: {kp, ki, kd, ...}, rate: {kp, ki, kd,
// out_limit, ...} (see saturated_pid.hpp), max_rate_radps [x, y, z], rate_d_cutoff_hz.
//
// Threading: one owner; update() is RT-safe. NaN/inf inputs: Status::nonfinite_input and the
// last valid torque is held (zero before the first valid update).

#include "lfc/control/saturated_pid.hpp"
#include "lfc/model/status.hpp"
#include "lfc/model/vehicle.hpp"

#include <Eigen/Core>

#include <array>
#include <Eigen/Geometry>

namespace lfc::control {

struct AttitudeConfig {
  PidConfig attitude;
  PidConfig rate;
  Eigen::Vector3d max_rate_radps = Eigen::Vector3d::Constant(6.0);
  double rate_d_cutoff_hz = 40.0;

  /// The one (key, range) table of the number keys, read by from_section and checked by
  /// validate() (the vector gains keep their ranges in validate()).
  static const std::array<config::NumberKey<AttitudeConfig>, 1>& number_keys();
  static AttitudeConfig from_section(const config::Section& s);
  void validate(const Checker& c) const;
};

struct AttitudeState {
  Eigen::Vector3d attitude_error_B_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_sp_B_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_a_B_radps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_B_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_rate_error_radps = Eigen::Vector3d::Zero();
  bool initialized = false;
};

class AttitudeController {
 public:
  /// Throws ConfigError on a bad config or vehicle.
  AttitudeController(const AttitudeConfig& config, const model::VehicleParams& vehicle);

  /// One update. dt_s in (0, 0.1]. RT-safe.
  Status update(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& omega_B_radps,
                const Eigen::Quaterniond& q_WB_desired, double dt_s) noexcept;
  [[nodiscard]] const Eigen::Vector3d& torque_B_Nm() const noexcept { return state_.torque_B_Nm; }
  [[nodiscard]] const AttitudeState& state() const noexcept { return state_; }
  void reset() noexcept;

 private:
  AttitudeConfig config_;
  Eigen::Vector3d inertia_kgm2_;
  SaturatedPid3 attitude_pid_;
  SaturatedPid3 rate_pid_;
  AttitudeState state_;
  double alpha_dt_s_ = 0.0;
  double alpha_ = 0.0;
};

}  // namespace lfc::control
