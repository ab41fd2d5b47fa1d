#include "lfc/model/quadrotor.hpp"

#include "lfc/model/check.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lfc::model {

DisturbanceModel DisturbanceModel::from_section(const config::Section& s) {
  DisturbanceModel d;
  d.constant_force_W_N = read_vector3(s, "force_W_N", Eigen::Vector3d::Zero());
  d.constant_torque_B_Nm = read_vector3(s, "torque_B_Nm", Eigen::Vector3d::Zero());
  const Checker c(s);
  c.range("force_W_N", d.constant_force_W_N, -100.0, 100.0);
  c.range("torque_B_Nm", d.constant_torque_B_Nm, -10.0, 10.0);
  if (s.has("gust")) {
    const config::Section g = s.section("gust");
    d.gust_force_W_N = read_vector3(g, "force_W_N", Eigen::Vector3d::Zero());
    d.gust_torque_B_Nm = read_vector3(g, "torque_B_Nm", Eigen::Vector3d::Zero());
    d.gust_start_s = g.number("start_s", {0.0, 1e6});
    d.gust_duration_s = g.number("duration_s", {0.01, 1e6});
    const Checker gc(g);
    gc.range("force_W_N", d.gust_force_W_N, -100.0, 100.0);
    gc.range("torque_B_Nm", d.gust_torque_B_Nm, -10.0, 10.0);
    g.finish();
  }
  s.finish();
  return d;
}

Disturbance DisturbanceModel::at(double t_s) const noexcept {
  Disturbance d{constant_force_W_N, constant_torque_B_Nm};
  const double u = (t_s - gust_start_s) / gust_duration_s;
  if (u >= 0.0 && u <= 1.0) {
    const double shape = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * u));
    d.force_W_N += shape * gust_force_W_N;
    d.torque_B_Nm += shape * gust_torque_B_Nm;
  }
  return d;
}

Quadrotor::Quadrotor(const VehicleParams& params) : params_(params) {
  params_.validate();
  for (int i = 0; i < kMotorCount; ++i) {
    motor_pos_B_m_[static_cast<std::size_t>(i)] = params_.motor_position_B_m(i);
    motor_yaw_sign_[static_cast<std::size_t>(i)] = VehicleParams::motor_yaw_sign(i);
  }
}

void Quadrotor::reset(const QuadState& s) {
  state_ = s;
  state_.q_WB.normalize();
}

void Quadrotor::reset_hover(const Eigen::Vector3d& pos_W_m) {
  QuadState s;
  s.pos_W_m = pos_W_m;
  const double w = std::sqrt(params_.hover_thrust_N() / (kMotorCount * params_.thrust_coeff_N_per_radps2));
  s.motor_speed_radps.fill(w);
  const double w2min = params_.motor_min_speed_radps * params_.motor_min_speed_radps;
  const double w2max = params_.motor_max_speed_radps * params_.motor_max_speed_radps;
  last_cmd_.fill((w * w - w2min) / (w2max - w2min));
  reset(s);
}

Eigen::Vector3d Quadrotor::angular_momentum_W() const noexcept {
  return state_.q_WB * params_.inertia_kgm2.cwiseProduct(state_.omega_B_radps);
}

double Quadrotor::total_thrust_N() const noexcept {
  double t = 0.0;
  for (double w : state_.motor_speed_radps) t += params_.thrust_coeff_N_per_radps2 * w * w;
  return t;
}

// State layout: pos(0..2) vel(3..5) quaternion w,x,y,z (6..9) omega(10..12) motor speeds (13..16).
Quadrotor::Vec Quadrotor::derivative(const Vec& x, const std::array<double, kMotorCount>& speed_cmd) const noexcept {
  const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector3d w = x.segment<3>(10);
  const Eigen::Vector3d& J = params_.inertia_kgm2;
  const double kf = params_.thrust_coeff_N_per_radps2;
  const double kappa = params_.drag_coeff_Nm_per_radps2;

  double thrust = 0.0;
  Eigen::Vector3d torque = disturbance_.torque_B_Nm;
  Vec dx;
  for (int i = 0; i < kMotorCount; ++i) {
    const double s = std::clamp(x[13 + i], params_.motor_min_speed_radps, params_.motor_max_speed_radps);
    const double f = kf * s * s;
    thrust += f;
    const Eigen::Vector3d& r = motor_pos_B_m_[static_cast<std::size_t>(i)];
    torque += Eigen::Vector3d(r.y() * f, -r.x() * f, motor_yaw_sign_[static_cast<std::size_t>(i)] * kappa * s * s);
    dx[13 + i] = (speed_cmd[static_cast<std::size_t>(i)] - x[13 + i]) / params_.motor_time_constant_s;
  }
  const Eigen::Vector3d force_W = q * Eigen::Vector3d(0.0, 0.0, thrust) -
                                  Eigen::Vector3d(0.0, 0.0, params_.mass_kg * kGravity_mps2) -
                                  params_.linear_drag_N_per_mps * v + disturbance_.force_W_N;
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = force_W / params_.mass_kg;
  // dq/dt = 1/2 q (0, w)
  const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  dx[6] = 0.5 * qd.w();
  dx[7] = 0.5 * qd.x();
  dx[8] = 0.5 * qd.y();
  dx[9] = 0.5 * qd.z();
  const Eigen::Vector3d Jw = J.cwiseProduct(w);
  dx.segment<3>(10) = (torque - w.cross(Jw)).cwiseQuotient(J);
  return dx;
}

Status Quadrotor::step(const MotorCommand& cmd, double dt_s) noexcept {
  if (!valid_dt(dt_s, 0.02)) return Status::bad_dt;
  Status status = Status::ok;
  bool cmd_ok = true;
  for (double c : cmd) cmd_ok = cmd_ok && finite(c);
  if (cmd_ok) {
    for (std::size_t i = 0; i < cmd.size(); ++i) last_cmd_[i] = std::clamp(cmd[i], 0.0, 1.0);
  } else {
    status = Status::nonfinite_input;
  }
  const double w2min = params_.motor_min_speed_radps * params_.motor_min_speed_radps;
  const double w2max = params_.motor_max_speed_radps * params_.motor_max_speed_radps;
  std::array<double, kMotorCount> speed_cmd{};
  for (std::size_t i = 0; i < speed_cmd.size(); ++i) speed_cmd[i] = std::sqrt(w2min + last_cmd_[i] * (w2max - w2min));

  Vec x;
  x.segment<3>(0) = state_.pos_W_m;
  x.segment<3>(3) = state_.vel_W_mps;
  x[6] = state_.q_WB.w();
  x[7] = state_.q_WB.x();
  x[8] = state_.q_WB.y();
  x[9] = state_.q_WB.z();
  x.segment<3>(10) = state_.omega_B_radps;
  for (int i = 0; i < kMotorCount; ++i) x[13 + i] = state_.motor_speed_radps[static_cast<std::size_t>(i)];

  const Vec k1 = derivative(x, speed_cmd);
  const Vec k2 = derivative(x + 0.5 * dt_s * k1, speed_cmd);
  const Vec k3 = derivative(x + 0.5 * dt_s * k2, speed_cmd);
  const Vec k4 = derivative(x + dt_s * k3, speed_cmd);
  const Vec xn = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (!finite(xn)) return Status::nonfinite_input;  // a disturbance with a NaN: keep the last state

  state_.pos_W_m = xn.segment<3>(0);
  state_.vel_W_mps = xn.segment<3>(3);
  state_.q_WB = Eigen::Quaterniond(xn[6], xn[7], xn[8], xn[9]).normalized();
  state_.omega_B_radps = xn.segment<3>(10);
  for (int i = 0; i < kMotorCount; ++i) {
    state_.motor_speed_radps[static_cast<std::size_t>(i)] =
        std::clamp(xn[13 + i], params_.motor_min_speed_radps, params_.motor_max_speed_radps);
  }
  return status;
}

}  // namespace lfc::model
