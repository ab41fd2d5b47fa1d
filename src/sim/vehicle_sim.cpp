#include "lfc/sim/vehicle_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lfc::sim {

Eigen::Quaterniond quat_from_euler_zyx(double roll_rad, double pitch_rad, double yaw_rad) noexcept {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

VehicleSim::VehicleSim(const VehicleSimConfig& config)
    : cfg_(config), plant_(config.vehicle), mixer_(config.vehicle), attitude_(config.attitude, config.vehicle) {
  if (!(cfg_.esc_timeout_s > 0.0) || !(cfg_.setpoint_timeout_s > 0.0)) {
    throw std::invalid_argument("VehicleSimConfig: esc_timeout_s and setpoint_timeout_s must be > 0");
  }
  model::QuadState s;
  s.pos_W_m = cfg_.start_pos_W_m;
  s.pos_W_m.z() = cfg_.ground_z_m;
  plant_.reset(s);
  max_total_thrust_N_ = model::kMotorCount * cfg_.vehicle.max_motor_thrust_N();
}

void VehicleSim::attitude_setpoint(bool armed, const Eigen::Quaterniond& q_WB_des, double thrust_fraction,
                                   double now_s) noexcept {
  if (!q_WB_des.coeffs().allFinite() || !std::isfinite(thrust_fraction)) return;  // a real FC drops it
  sp_armed_ = armed;
  sp_q_WB_ = q_WB_des.normalized();
  sp_thrust_fraction_ = std::clamp(thrust_fraction, 0.0, 1.0);
  sp_time_s_ = now_s;
}

void VehicleSim::raw_command(std::span<const std::int16_t> cmd, double now_s) noexcept {
  for (std::size_t i = 0; i < raw_.size(); ++i) {
    const double v = i < cmd.size() ? static_cast<double>(cmd[i]) / 8191.0 : 0.0;
    raw_[i] = std::clamp(v, 0.0, 1.0);  // reverse (negative) is not used by a quadrotor: stop
  }
  raw_time_s_ = now_s;
}

void VehicleSim::set_esc_failed(std::size_t i, bool failed) noexcept {
  if (i < failed_.size()) failed_[i] = failed;
}

bool VehicleSim::motors_stopped() const noexcept {
  return std::all_of(motors_.begin(), motors_.end(), [](double c) { return c <= 0.0; });
}

double VehicleSim::motor_speed_radps(std::size_t i) const noexcept {
  return i < model::kMotorCount ? plant_.state().motor_speed_radps[i] : 0.0;
}

void VehicleSim::step(double now_s, double dt_s) noexcept {
  const bool raw_fresh = now_s - raw_time_s_ <= cfg_.esc_timeout_s;
  const bool sp_fresh = now_s - sp_time_s_ <= cfg_.setpoint_timeout_s;
  const model::QuadState& s = plant_.state();
  if (raw_fresh && raw_time_s_ >= sp_time_s_) {
    motors_ = raw_;
    attitude_.reset();
    source_ = MotorSource::kRawCommand;
  } else if (sp_fresh && sp_armed_) {
    attitude_.update(s.q_WB, s.omega_B_radps, sp_q_WB_, dt_s);
    mixer_.mix(sp_thrust_fraction_ * max_total_thrust_N_, attitude_.torque_B_Nm(), mix_);
    motors_ = mix_.command;
    source_ = MotorSource::kAttitudeSetpoint;
    // Sitting on the ground, the integrators must not wind up against the floor.
    if (on_ground_ && sp_thrust_fraction_ * max_total_thrust_N_ < cfg_.vehicle.hover_thrust_N()) attitude_.reset();
  } else {
    motors_.fill(0.0);
    attitude_.reset();
    source_ = MotorSource::kNone;
  }
  for (std::size_t i = 0; i < failed_.size(); ++i) {
    if (failed_[i]) {
      motors_[i] = 0.0;
      ++errors_[i];
    }
  }
  plant_.step(motors_, dt_s);
  contact_ground();
}

void VehicleSim::contact_ground() noexcept {
  model::QuadState s = plant_.state();
  if (s.pos_W_m.z() > cfg_.ground_z_m + 1e-4) {
    if (on_ground_) ever_airborne_ = true;
    on_ground_ = false;
    return;
  }
  if (s.pos_W_m.z() >= cfg_.ground_z_m && on_ground_) return;
  if (!on_ground_) {
    last_touchdown_mps_ = std::max(0.0, -s.vel_W_mps.z());
    max_touchdown_mps_ = std::max(max_touchdown_mps_, last_touchdown_mps_);
  }
  on_ground_ = true;
  if (s.vel_W_mps.z() < 0.0 || s.pos_W_m.z() < cfg_.ground_z_m) {
    // Floor contact: stop, level, keep the heading (friction and the landing gear).
    const Eigen::Vector3d x_B = s.q_WB * Eigen::Vector3d::UnitX();
    const double yaw = std::atan2(x_B.y(), x_B.x());
    s.pos_W_m.z() = cfg_.ground_z_m;
    s.vel_W_mps.setZero();
    s.omega_B_radps.setZero();
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    plant_.reset(s);
  }
}

}  // namespace lfc::sim
