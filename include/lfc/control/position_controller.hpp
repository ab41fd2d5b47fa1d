#pragma once
// lfc::control::PositionController: the navigation layer u_p of the paper (eq. (8)), a
// saturated PID on the position error that gives the desired acceleration, then the collective
// thrust and the desired attitude for a yaw.
//
//   u_p = acc_ff + sat(PID(pos_ref - pos, vel_ref - vel))                 (m/s^2, in W = ENU)
//   paper: u_p = g e3 - (T/m) R e3 (NED);  here (ENU): u_p = (T/m) R e_z - g e_z, so
//   a_cmd = u_p + g e_z,  T = m |a_cmd|,  z_B,des = a_cmd / |a_cmd|
// Limits applied to a_cmd in this order: a_cmd.z >= min_vertical_accel_mps2 (never command
// falling faster than that), tilt(z_B,des) <= max_tilt_deg (horizontal part scaled), thrust in
// [min_thrust_ratio, max_thrust_ratio] x the vehicle's full thrust. Anti-windup: the
// horizontal integrators freeze while the tilt limit is active, the vertical one while the
// thrust limit is active (and each axis while its PID output is saturated).
// The desired attitude has z_B,des and the heading yaw_rad (x_B in the vertical plane of yaw).
//
// Config keys (YAML `position:`): pid: {kp, ki, kd, p_limit, i_limit, d_limit, out_limit},
// max_tilt_deg, min_thrust_ratio, max_thrust_ratio, min_vertical_accel_mps2.
//
// Threading: one owner; update() is RT-safe. A setpoint or state with a NaN/inf is rejected:
// Status::nonfinite_input and the previous output is held (hover thrust, level, before the
// first valid update).

#include "lfc/control/saturated_pid.hpp"
#include "lfc/model/status.hpp"
#include "lfc/model/vehicle.hpp"

#include <Eigen/Core>

#include <array>
#include <Eigen/Geometry>

namespace lfc::control {

struct PositionConfig {
  PidConfig pid;
  double max_tilt_deg = 30.0;
  double min_thrust_ratio = 0.05;
  double max_thrust_ratio = 0.9;
  double min_vertical_accel_mps2 = -5.0;

  /// The one (key, range) table of the number keys, read by from_section and checked by
  /// validate() (the vector gains keep their ranges in validate()).
  static const std::array<config::NumberKey<PositionConfig>, 4>& number_keys();
  static PositionConfig from_section(const config::Section& s);
  void validate(const Checker& c) const;
};

struct PositionSetpoint {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_W_mps2 = Eigen::Vector3d::Zero();  ///< feed-forward
  double yaw_rad = 0.0;
};

struct PositionOutput {
  Eigen::Vector3d u_p_W_mps2 = Eigen::Vector3d::Zero();  ///< after the limits
  double thrust_N = 0.0;
  Eigen::Quaterniond q_WB_desired = Eigen::Quaterniond::Identity();
  double roll_desired_rad = 0.0;   ///< Z-Y-X Euler angles of q_WB_desired (lfc/common/attitude.hpp)
  double pitch_desired_rad = 0.0;
  double yaw_desired_rad = 0.0;
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class PositionController {
 public:
  /// Throws ConfigError on a bad config or vehicle.
  PositionController(const PositionConfig& config, const model::VehicleParams& vehicle);

  /// One update. dt_s in (0, 0.1]. RT-safe.
  Status update(const PositionSetpoint& sp, const Eigen::Vector3d& pos_W_m, const Eigen::Vector3d& vel_W_mps,
                double dt_s) noexcept;
  [[nodiscard]] const PositionOutput& output() const noexcept { return out_; }
  [[nodiscard]] const PidState& pid_state() const noexcept { return pid_.state(); }
  void reset() noexcept;

 private:
  PositionConfig config_;
  double mass_kg_;
  double full_thrust_N_;
  SaturatedPid3 pid_;
  PositionOutput out_;
  Eigen::Vector3d freeze_ = Eigen::Vector3d::Zero();
};

}  // namespace lfc::control
