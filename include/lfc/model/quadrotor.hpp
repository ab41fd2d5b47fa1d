#pragma once
// lfc::model::Quadrotor: the plant, a Newton-Euler rigid body (paper eqs. (1)-(4)) with four
// lagged rotors, integrated with RK4. Used by the offline runner and the simulator.
//
// Frames and signs (the paper is NED-style, we are ENU/FLU):
//   paper (2):  m dV/dt = -T R e3 + m g e3 + D       (z down, thrust along -z_B)
//   here:       m dv_W/dt = R_WB (0, 0, sum f_i) - m g e_z - k_drag v_W + F_dist_W   (z up)
//   paper (3)-(4) are unchanged: dR/dt = R [w]x, J dw/dt = -w x J w + tau + tau_dist (w in B).
// Attitude is a unit quaternion q_WB (renormalised after each step). There is no ground: the
// vehicle is airborne for the whole run.
//
// Threading: a plain object, one owner. step() is RT-safe (no allocation, no exceptions).

#include "lfc/model/status.hpp"
#include "lfc/model/vehicle.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace lfc::model {

/// Per-motor command, the fraction of the thrust span in [0, 1] (see vehicle.hpp).
using MotorCommand = std::array<double, kMotorCount>;

struct QuadState {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B_radps = Eigen::Vector3d::Zero();
  std::array<double, kMotorCount> motor_speed_radps{};
};

/// External force and torque, held constant over one step.
struct Disturbance {
  Eigen::Vector3d force_W_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_B_Nm = Eigen::Vector3d::Zero();
};

/// Configurable disturbance: constant terms plus an optional "1 - cos" gust
///   F(t) = F_const + F_gust (1 - cos(2 pi (t - start) / duration)) / 2,  start <= t <= start + duration
/// and the same shape for the torque. Evaluated by the runner at each physics step; RT-safe.
struct DisturbanceModel {
  Eigen::Vector3d constant_force_W_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d constant_torque_B_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_force_W_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d gust_torque_B_Nm = Eigen::Vector3d::Zero();
  double gust_start_s = 0.0;
  double gust_duration_s = 1.0;

  /// Keys: force_W_N, torque_B_Nm, gust: {force_W_N, torque_B_Nm, start_s, duration_s}; all optional.
  static DisturbanceModel from_section(const config::Section& s);
  [[nodiscard]] Disturbance at(double t_s) const noexcept;
};

class Quadrotor {
 public:
  /// Validates the parameters (throws ConfigError); starts at rest at the origin, motors stopped.
  explicit Quadrotor(const VehicleParams& params);
  Quadrotor(const Quadrotor&) = default;
  Quadrotor& operator=(const Quadrotor&) = default;

  /// Sets the whole state; the quaternion is normalised. Not checked for NaN (set-up only).
  void reset(const QuadState& s);
  /// Motors spinning at the speed that holds the weight, body at rest at pos_W_m, level, yaw 0.
  void reset_hover(const Eigen::Vector3d& pos_W_m);
  void set_disturbance(const Disturbance& d) noexcept { disturbance_ = d; }

  /// Advances by dt_s (0 < dt_s <= 0.02) with RK4. Commands are clamped to [0, 1]; a command
  /// with a NaN/inf is rejected and the last valid command is used (Status::nonfinite_input).
  /// Status::bad_dt leaves the state unchanged. RT-safe.
  Status step(const MotorCommand& cmd, double dt_s) noexcept;

  [[nodiscard]] const QuadState& state() const noexcept { return state_; }
  [[nodiscard]] const VehicleParams& params() const noexcept { return params_; }
  /// Body-frame angular momentum J w, expressed in W (conserved when torque-free).
  [[nodiscard]] Eigen::Vector3d angular_momentum_W() const noexcept;
  /// Total rotor thrust along +z_B at the current motor speeds.
  [[nodiscard]] double total_thrust_N() const noexcept;

 private:
  using Vec = Eigen::Matrix<double, 17, 1>;
  [[nodiscard]] Vec derivative(const Vec& x, const std::array<double, kMotorCount>& speed_cmd) const noexcept;

  VehicleParams params_;
  std::array<Eigen::Vector3d, kMotorCount> motor_pos_B_m_;  // cached from params_
  std::array<double, kMotorCount> motor_yaw_sign_{};
  QuadState state_;
  Disturbance disturbance_;
  MotorCommand last_cmd_{};
};

}  // namespace lfc::model
