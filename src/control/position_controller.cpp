#include "lfc/control/position_controller.hpp"

#include "lfc/common/attitude.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lfc::control {

const std::array<config::NumberKey<PositionConfig>, 4>& PositionConfig::number_keys() {
  using config::Range;
  static const std::array<config::NumberKey<PositionConfig>, 4> keys{{
      {"max_tilt_deg", &PositionConfig::max_tilt_deg, Range{1.0, 60.0}},
      {"min_thrust_ratio", &PositionConfig::min_thrust_ratio, Range{0.0, 0.5}},
      {"max_thrust_ratio", &PositionConfig::max_thrust_ratio, Range{0.1, 1.0}},
      {"min_vertical_accel_mps2", &PositionConfig::min_vertical_accel_mps2, Range{-model::kGravity_mps2 + 0.5, 0.0}},
  }};
  return keys;
}

PositionConfig PositionConfig::from_section(const config::Section& s) {
  PositionConfig c;
  const config::Section pid = s.section("pid");
  c.pid = PidConfig::from_section(pid, 100.0, 100.0);
  pid.finish();
  config::read_numbers(s, c, number_keys());
  c.validate(Checker(s));
  s.finish();
  return c;
}

void PositionConfig::validate(const Checker& c) const {
  pid.validate(c, 100.0, 100.0);
  c.numbers(*this, number_keys());
  c.require(max_thrust_ratio >= min_thrust_ratio, "max_thrust_ratio",
            "must be at least min_thrust_ratio (" + config::format_number(min_thrust_ratio) + ")");
}

PositionController::PositionController(const PositionConfig& config, const model::VehicleParams& vehicle)
    : config_(config), mass_kg_(vehicle.mass_kg),
      full_thrust_N_(model::kMotorCount * vehicle.max_motor_thrust_N()), pid_(config.pid) {
  config_.validate(Checker("position_controller"));
  vehicle.validate();
  reset();
}

void PositionController::reset() noexcept {
  pid_.reset();
  out_ = PositionOutput{};
  out_.thrust_N = mass_kg_ * model::kGravity_mps2;
  freeze_.setZero();
}

Status PositionController::update(const PositionSetpoint& sp, const Eigen::Vector3d& pos_W_m,
                                  const Eigen::Vector3d& vel_W_mps, double dt_s) noexcept {
  if (!valid_dt(dt_s, 0.1)) return Status::bad_dt;
  if (!finite(sp.pos_W_m) || !finite(sp.vel_W_mps) || !finite(sp.acc_W_mps2) || !finite(sp.yaw_rad) ||
      !finite(pos_W_m) || !finite(vel_W_mps)) {
    return Status::nonfinite_input;
  }
  const Eigen::Vector3d fb = pid_.update(sp.pos_W_m - pos_W_m, sp.vel_W_mps - vel_W_mps, dt_s, freeze_);
  const Eigen::Vector3d g_W(0.0, 0.0, model::kGravity_mps2);
  Eigen::Vector3d a = sp.acc_W_mps2 + fb + g_W;

  a.z() = std::max(a.z(), model::kGravity_mps2 + config_.min_vertical_accel_mps2);
  const double max_h = a.z() * std::tan(config_.max_tilt_deg * std::numbers::pi / 180.0);
  const double h = a.head<2>().norm();
  const bool tilt_limited = h > max_h;
  if (tilt_limited) a.head<2>() *= max_h / h;

  const double t_min = config_.min_thrust_ratio * full_thrust_N_;
  const double t_max = config_.max_thrust_ratio * full_thrust_N_;
  const double t_raw = mass_kg_ * a.norm();
  const double thrust = std::clamp(t_raw, t_min, t_max);
  const bool thrust_limited = thrust != t_raw;
  freeze_ = Eigen::Vector3d(tilt_limited ? 1.0 : 0.0, tilt_limited ? 1.0 : 0.0, thrust_limited ? 1.0 : 0.0);

  const Eigen::Vector3d z_B = a.normalized();
  const Eigen::Vector3d x_C(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0.0);
  Eigen::Vector3d y_B = z_B.cross(x_C);
  if (y_B.norm() < 1e-6) y_B = Eigen::Vector3d::UnitY();  // cannot happen within the tilt limit
  y_B.normalize();
  const Eigen::Vector3d x_B = y_B.cross(z_B);
  Eigen::Matrix3d R;
  R.col(0) = x_B;
  R.col(1) = y_B;
  R.col(2) = z_B;

  out_.u_p_W_mps2 = (thrust / mass_kg_) * z_B - g_W;
  out_.thrust_N = thrust;
  out_.q_WB_desired = Eigen::Quaterniond(R).normalized();
  const EulerZyx e = euler_zyx(R);
  out_.roll_desired_rad = e.roll_rad;
  out_.pitch_desired_rad = e.pitch_rad;
  out_.yaw_desired_rad = e.yaw_rad;
  out_.tilt_limited = tilt_limited;
  out_.thrust_limited = thrust_limited;
  return Status::ok;
}

}  // namespace lfc::control
