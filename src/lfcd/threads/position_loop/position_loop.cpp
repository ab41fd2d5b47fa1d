#include "position_loop.hpp"

#include "lfc/common/clock.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

namespace {

void euler_zyx(const Eigen::Quaterniond& q, double& roll, double& pitch, double& yaw) noexcept {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  yaw = std::atan2(R(1, 0), R(0, 0));
  pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  roll = std::atan2(R(2, 1), R(2, 2));
}

}  // namespace

PositionLoop::PositionLoop(const DaemonConfig& config, rt::LatestValue<ReferenceState>& in,
                           rt::LatestValue<AttitudeCommand>& out)
    : cfg_(config), in_(in), out_(out), ctl_(config.gains.position, config.vehicle), descent_(config.descent) {
  hover_N_ = cfg_.vehicle.hover_thrust_N();
  max_thrust_N_ = 4.0 * cfg_.vehicle.max_motor_thrust_N();
  yaw_hold_rad_ = cfg_.reference.yaw_rad;
}

void PositionLoop::cycle(rt::CycleContext& ctx) noexcept {
  ReferenceState r;
  if (in_.read(r) == 0) return;
  const std::int64_t now = mono_now_ns();
  // dt from the mocap stamps the reference was built on (the plant's clock), clamped.
  double dt_s = 0.01;
  if (r.mocap_valid_at_ns > last_valid_at_ns_ && last_valid_at_ns_ > 0) {
    dt_s = static_cast<double>(r.mocap_valid_at_ns - last_valid_at_ns_) * 1e-9;
  } else if (last_cycle_ns_ > 0) {
    dt_s = static_cast<double>(now - last_cycle_ns_) * 1e-9;
  }
  dt_s = std::clamp(dt_s, 1e-3, 0.05);
  if (r.mocap_valid_at_ns > 0) last_valid_at_ns_ = r.mocap_valid_at_ns;
  last_cycle_ns_ = now;

  const Eigen::Quaterniond q_now = eigq(r.mocap_q_WB);
  AttitudeCommand c;
  c.action = r.action;
  switch (r.action) {
    case flight::Action::kTrack: {
      control::PositionSetpoint sp;
      sp.pos_W_m = eig(r.pos_W_m);
      sp.vel_W_mps = eig(r.vel_W_mps);
      sp.acc_W_mps2 = eig(r.acc_W_mps2);
      sp.yaw_rad = r.yaw_rad;
      if (last_action_ != flight::Action::kTrack) ctl_.reset();
      ctl_.update(sp, eig(r.mocap_pos_W_m), eig(r.mocap_vel_W_mps), dt_s);
      const control::PositionOutput& o = ctl_.output();
      c.armed = true;
      c.thrust_N = o.thrust_N;
      c.q_WB_des = arrq(o.q_WB_desired);
      c.force_W_N = arr(o.thrust_N * (o.q_WB_desired * Eigen::Vector3d::UnitZ()));
      c.saturated = o.tilt_limited || o.thrust_limited;
      // Hover estimate: the vertical thrust while tracking, low-passed (used by a blind descent).
      const double vertical_N = c.force_W_N[2];
      const double alpha = std::min(1.0, dt_s / cfg_.reference.hover_filter_s);
      if (std::isfinite(vertical_N) && vertical_N > 0.5 * cfg_.vehicle.hover_thrust_N()) {
        hover_N_ += alpha * (vertical_N - hover_N_);
      }
      yaw_hold_rad_ = r.yaw_rad;
      break;
    }
    case flight::Action::kLevelDescend: {
      if (last_action_ != flight::Action::kLevelDescend) descent_.start(r.mocap_vel_W_mps[2], hover_N_);
      c.armed = true;
      c.thrust_N = descent_.step(dt_s);
      c.q_WB_des = arrq(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_hold_rad_, Eigen::Vector3d::UnitZ())));
      c.force_W_N = {0.0, 0.0, c.thrust_N};
      break;
    }
    case flight::Action::kIdle:
      c.armed = true;
      c.idle = true;
      c.q_WB_des = arrq(q_now);
      break;
    case flight::Action::kMotorsOff:
      c.armed = false;
      break;
  }
  last_action_ = r.action;
  c.thrust_fraction = std::clamp(c.thrust_N / max_thrust_N_, 0.0, 1.0);
  euler_zyx(eigq(c.q_WB_des), c.roll_rad, c.pitch_rad, c.yaw_rad);
  c.mocap_receive_ns = r.mocap_receive_ns;
  c.mocap_sent_realtime_ns = r.mocap_sent_realtime_ns;
  c.reference_generated_ns = r.generated_ns;
  c.seq = cmd_.seq + 1;
  c.stamp_ns = now;
  c.position_done_ns = mono_now_ns();
  cmd_ = c;
  out_.write(cmd_);  // wakes the CAN interface
  ctx.input_stamp_ns = r.mocap_receive_ns > 0 ? r.mocap_receive_ns : rt::kNoInput;
}

}  // namespace lfc::lfcd
