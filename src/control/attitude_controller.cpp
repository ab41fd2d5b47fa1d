#include "lfc/control/attitude_controller.hpp"

#include <cmath>
#include <numbers>

namespace lfc::control {

const std::array<config::NumberKey<AttitudeConfig>, 1>& AttitudeConfig::number_keys() {
  static const std::array<config::NumberKey<AttitudeConfig>, 1> keys{{
      {"rate_d_cutoff_hz", &AttitudeConfig::rate_d_cutoff_hz, config::Range{1.0, 1000.0}},
  }};
  return keys;
}

AttitudeConfig AttitudeConfig::from_section(const config::Section& s) {
  AttitudeConfig c;
  const config::Section att = s.section("attitude");
  c.attitude = PidConfig::from_section(att, 1e3, 1e3);
  att.finish();
  const config::Section rate = s.section("rate");
  c.rate = PidConfig::from_section(rate, 1e3, 1e5);
  rate.finish();
  c.max_rate_radps = read_vector3(s, "max_rate_radps", c.max_rate_radps);
  config::read_numbers(s, c, number_keys());
  c.validate(Checker(s));
  s.finish();
  return c;
}

void AttitudeConfig::validate(const Checker& c) const {
  attitude.validate(c, 1e3, 1e3);
  rate.validate(c, 1e3, 1e5);
  c.range("max_rate_radps", max_rate_radps, 0.1, 50.0);
  c.numbers(*this, number_keys());
}

AttitudeController::AttitudeController(const AttitudeConfig& config, const model::VehicleParams& vehicle)
    : config_(config), inertia_kgm2_(vehicle.inertia_kgm2), attitude_pid_(config.attitude), rate_pid_(config.rate) {
  config_.validate(Checker("attitude_controller"));
  vehicle.validate();
}

void AttitudeController::reset() noexcept {
  attitude_pid_.reset();
  rate_pid_.reset();
  state_ = AttitudeState{};
}

Status AttitudeController::update(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& omega_B_radps,
                                  const Eigen::Quaterniond& q_WB_desired, double dt_s) noexcept {
  if (!valid_dt(dt_s, 0.1)) return Status::bad_dt;
  if (!finite(q_WB.coeffs()) || !finite(omega_B_radps) || !finite(q_WB_desired.coeffs()) ||
      q_WB.norm() < 0.5 || q_WB_desired.norm() < 0.5) {
    return Status::nonfinite_input;
  }
  Eigen::Quaterniond q_err = q_WB.normalized().conjugate() * q_WB_desired.normalized();
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();  // shortest rotation
  const Eigen::Vector3d v = q_err.vec();
  const double s = v.norm();
  const double angle = 2.0 * std::atan2(s, q_err.w());
  const Eigen::Vector3d e_att = s > 1e-12 ? Eigen::Vector3d(v * (angle / s)) : Eigen::Vector3d(2.0 * v);

  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_sp = attitude_pid_.update(e_att, zero, dt_s);
  rate_sp = rate_sp.cwiseMax(-config_.max_rate_radps).cwiseMin(config_.max_rate_radps);

  const Eigen::Vector3d rate_err = rate_sp - omega_B_radps;
  if (dt_s != alpha_dt_s_) {  // the loop rate rarely changes: cache the filter coefficient
    alpha_dt_s_ = dt_s;
    alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.rate_d_cutoff_hz * dt_s);
  }
  const double alpha = alpha_;
  Eigen::Vector3d rate_err_dot = zero;
  if (state_.initialized) {
    const Eigen::Vector3d filtered = state_.filtered_rate_error_radps + alpha * (rate_err - state_.filtered_rate_error_radps);
    rate_err_dot = (filtered - state_.filtered_rate_error_radps) / dt_s;
    state_.filtered_rate_error_radps = filtered;
  } else {
    state_.filtered_rate_error_radps = rate_err;
    state_.initialized = true;
  }
  const Eigen::Vector3d u_a = rate_pid_.update(rate_err, rate_err_dot, dt_s);
  const Eigen::Vector3d Jw = inertia_kgm2_.cwiseProduct(omega_B_radps);
  state_.attitude_error_B_rad = e_att;
  state_.rate_sp_B_radps = rate_sp;
  state_.u_a_B_radps2 = u_a;
  state_.torque_B_Nm = inertia_kgm2_.cwiseProduct(u_a) + omega_B_radps.cross(Jw);
  return Status::ok;
}

}  // namespace lfc::control
