#include "output_stage.hpp"

#include "lfc/can/dronecan/frames.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

OutputStage::OutputStage(const DaemonConfig& config)
    : cfg_(config), attitude_(config.gains.attitude, config.vehicle), mixer_(config.vehicle) {}

void OutputStage::motors(const AttitudeCommand& c, const dronecan::AhrsSolution& a, double dt_s) noexcept {
  const std::size_t n = std::min(cfg_.can.esc_node_ids.size(), kMaxEscs);
  out_.send = OutputDecision::Send::kRawCommand;
  out_.raw = {};
  out_.raw_count = n;
  if (c.idle) {
    for (std::size_t i = 0; i < n; ++i) out_.raw[i] = static_cast<std::int16_t>(std::lround(cfg_.can.idle_command * 8191.0));
    return;
  }
  const auto w = dronecan::vec_frd_to_flu({a.angular_velocity[0], a.angular_velocity[1], a.angular_velocity[2]});
  attitude_.update(eigq(dronecan::attitude_enu_flu(a)), eig(w), eigq(c.q_WB_des), dt_s);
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
    attitude_.reset();
  } else if (cfg_.output_mode == OutputMode::kAttitude) {
    const double thrust = c->idle ? cfg_.can.idle_command : c->thrust_fraction;
    out_.send = OutputDecision::Send::kAttitudeSetpoint;
    out_.setpoint = dronecan::attitude_setpoint_from_enu_flu(true, c->roll_rad, c->pitch_rad, c->yaw_rad,
                                                             dronecan::AttitudeSetpoint::kYawModeAngle, thrust);
  } else {
    static const dronecan::AhrsSolution kNoAhrs{};
    motors(*c, in.ahrs != nullptr ? *in.ahrs : kNoAhrs, dt_s);
  }
  return out_;
}

}  // namespace lfc::lfcd
