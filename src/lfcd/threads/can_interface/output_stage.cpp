#include "output_stage.hpp"

#include "lfc/can/dronecan/frames.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

OutputStage::OutputStage(const StageConfig& config)
    : cfg_(config), attitude_(config.gains.attitude, config.vehicle), mixer_(config.vehicle) {}

const Eigen::Vector3d& MocapRate::update(const Eigen::Quaterniond& q_WB, std::int64_t capture_ns) noexcept {
  if (capture_ns == prev_ns_) return w_B_;
  const std::int64_t dt_ns = capture_ns - prev_ns_;
  if (prev_ns_ == 0 || dt_ns <= 0 || dt_ns > kMaxGapNs) {
    w_B_.setZero();
  } else {
    Eigen::Quaterniond dq = q_prev_.conjugate() * q_WB;
    if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();  // the short way
    const Eigen::AngleAxisd aa(dq.normalized());
    w_B_ = aa.axis() * (aa.angle() / (static_cast<double>(dt_ns) * 1e-9));
  }
  q_prev_ = q_WB;
  prev_ns_ = capture_ns;
  return w_B_;
}

void OutputStage::motors(const AttitudeCommand& c, const dronecan::AhrsSolution* a, double dt_s) noexcept {
  const std::size_t n = std::min(cfg_.can.esc_node_ids.size(), kMaxEscs);
  out_.send = OutputDecision::Send::kRawCommand;
  out_.raw = {};
  out_.raw_count = n;
  if (c.idle) {
    for (std::size_t i = 0; i < n; ++i) out_.raw[i] = static_cast<std::int16_t>(std::lround(cfg_.can.idle_command * 8191.0));
    out_.attitude_source = AttitudeSource::kNone;
    return;
  }
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  if (a != nullptr) {
    q_WB = eigq(dronecan::attitude_enu_flu(*a));
    w_B = eig(dronecan::vec_frd_to_flu({a->angular_velocity[0], a->angular_velocity[1], a->angular_velocity[2]}));
    out_.attitude_source = AttitudeSource::kAhrs;
  } else if (c.mocap_capture_ns > 0) {
    q_WB = eigq(c.q_WB_mocap);
    w_B = mocap_rate_.update(q_WB, c.mocap_capture_ns);
    out_.attitude_source = AttitudeSource::kMocap;
  } else {
    out_.attitude_source = AttitudeSource::kNone;
  }
  if (a != nullptr && c.mocap_capture_ns > 0) (void)mocap_rate_.update(eigq(c.q_WB_mocap), c.mocap_capture_ns);
  attitude_.update(q_WB, w_B, eigq(c.q_WB_des), dt_s);
  mixer_.mix(c.thrust_N, attitude_.torque_B_Nm(), mix_);
  for (std::size_t i = 0; i < n && i < mix_.command.size(); ++i) {
    out_.raw[i] = static_cast<std::int16_t>(std::lround(std::clamp(mix_.command[i], 0.0, 1.0) * 8191.0));
  }
}

const OutputDecision& OutputStage::step(const OutputInputs& in, std::int64_t now_ns) noexcept {
  const double dt_s = last_step_ns_ > 0 ? std::clamp(static_cast<double>(now_ns - last_step_ns_) * 1e-9, 1e-4, 0.05)
                                        : 0.0025;
  last_step_ns_ = now_ns;
  const AttitudeCommand* c = in.command;
  if (in.override.kill || in.override.shutdown || c == nullptr || !c->armed) {
    out_.send = OutputDecision::Send::kStop;
    out_.attitude_source = AttitudeSource::kNone;
    attitude_.reset();
    mocap_rate_.reset();
  } else if (cfg_.output_mode == OutputMode::kAttitude) {
    const double thrust = c->idle ? cfg_.can.idle_command : c->thrust_fraction;
    out_.send = OutputDecision::Send::kAttitudeSetpoint;
    out_.setpoint = dronecan::attitude_setpoint_from_enu_flu(true, c->roll_rad, c->pitch_rad, c->yaw_rad,
                                                             dronecan::AttitudeSetpoint::kYawModeAngle, thrust);
  } else {
    motors(*c, in.ahrs, dt_s);
  }
  return out_;
}

}  // namespace lfc::lfcd
