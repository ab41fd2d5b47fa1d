#include "lfc/model/mixer.hpp"

#include <algorithm>

namespace lfc::model {

Mixer::Mixer(const VehicleParams& params) {
  params.validate();
  const double kappa = params.drag_coeff_Nm_per_radps2 / params.thrust_coeff_N_per_radps2;
  for (int i = 0; i < kMotorCount; ++i) {
    const Eigen::Vector3d r = params.motor_position_B_m(i);
    allocation_.col(i) << 1.0, r.y(), -r.x(), VehicleParams::motor_yaw_sign(i) * kappa;
  }
  inverse_ = allocation_.inverse();
  f_min_N_ = params.min_motor_thrust_N();
  f_max_N_ = params.max_motor_thrust_N();
  for (int i = 0; i < kMotorCount; ++i) last_.thrust_N[static_cast<std::size_t>(i)] = f_min_N_;
}

Status Mixer::mix(double thrust_N, const Eigen::Vector3d& torque_B_Nm, MixerOutput& out) noexcept {
  if (!finite(thrust_N) || !finite(torque_B_Nm)) {
    out = last_;
    return Status::nonfinite_input;
  }
  const double span = f_max_N_ - f_min_N_;
  const Eigen::Vector4d rp = inverse_ * Eigen::Vector4d(0.0, torque_B_Nm.x(), torque_B_Nm.y(), 0.0);
  const Eigen::Vector4d yaw = inverse_ * Eigen::Vector4d(0.0, 0.0, 0.0, torque_B_Nm.z());
  bool saturated = false;

  Eigen::Vector4d f;
  const double spread = rp.maxCoeff() - rp.minCoeff();
  if (spread > span) {
    // Not even the roll/pitch torque fits: keep its direction, scale it to the span, no yaw.
    const Eigen::Vector4d scaled = rp * (span / spread);
    f = scaled.array() - scaled.minCoeff() + f_min_N_;
    saturated = true;
  } else {
    const double wanted = thrust_N / kMotorCount;
    const double base = std::clamp(wanted, f_min_N_ - rp.minCoeff(), f_max_N_ - rp.maxCoeff());
    saturated = base != wanted;
    f = rp.array() + base;
    double k = 1.0;
    for (int i = 0; i < kMotorCount; ++i) {
      if (yaw[i] > 0.0) k = std::min(k, (f_max_N_ - f[i]) / yaw[i]);
      if (yaw[i] < 0.0) k = std::min(k, (f_min_N_ - f[i]) / yaw[i]);
    }
    k = std::max(k, 0.0);
    saturated = saturated || k < 1.0;
    f += k * yaw;
  }
  for (int i = 0; i < kMotorCount; ++i) {
    const double fi = std::clamp(f[i], f_min_N_, f_max_N_);
    f[i] = fi;
    out.thrust_N[static_cast<std::size_t>(i)] = fi;
    out.command[static_cast<std::size_t>(i)] = span > 0.0 ? (fi - f_min_N_) / span : 0.0;
  }
  const Eigen::Vector4d achieved = allocation_ * f;
  out.thrust_achieved_N = achieved[0];
  out.torque_achieved_B_Nm = achieved.tail<3>();
  out.saturated = saturated;
  last_ = out;
  return Status::ok;
}

}  // namespace lfc::model
