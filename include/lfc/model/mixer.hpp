#pragma once
// lfc::model::Mixer: collective thrust and body torques -> per-motor thrust and MotorCommand.
//
// Allocation for the X layout of vehicle.hpp:
//   T = sum f_i,  tau_x = sum y_i f_i,  tau_y = -sum x_i f_i,  tau_z = sum s_i (k_m / k_f) f_i
// inverted once at construction. When the request does not fit the motors' thrust range the
// priorities are, in order: roll/pitch torque (scaled down as a whole only when even zero thrust
// margin cannot hold it), then collective thrust (shifted), then yaw torque (scaled). Attitude
// authority is therefore kept before thrust, and yaw gives way first.
//
// Threading: one owner; mix() is RT-safe (no allocation, no exceptions).

#include "lfc/model/quadrotor.hpp"
#include "lfc/model/status.hpp"
#include "lfc/model/vehicle.hpp"

#include <Eigen/Core>

#include <array>

namespace lfc::model {

struct MixerOutput {
  std::array<double, kMotorCount> thrust_N{};
  MotorCommand command{};
  double thrust_achieved_N = 0.0;
  Eigen::Vector3d torque_achieved_B_Nm = Eigen::Vector3d::Zero();
  bool saturated = false;  ///< the request was changed to fit the motors
};

class Mixer {
 public:
  /// Throws ConfigError when the vehicle parameters are invalid.
  explicit Mixer(const VehicleParams& params);

  /// Mixes a request. NaN/inf inputs are rejected: `out` keeps the previous valid output
  /// (zero thrust before the first one) and Status::nonfinite_input is returned. RT-safe.
  Status mix(double thrust_N, const Eigen::Vector3d& torque_B_Nm, MixerOutput& out) noexcept;
  [[nodiscard]] const MixerOutput& last() const noexcept { return last_; }

 private:
  Eigen::Matrix4d allocation_;  // [T, tau] = A f
  Eigen::Matrix4d inverse_;
  double f_min_N_;
  double f_max_N_;
  MixerOutput last_;
};

}  // namespace lfc::model
