#include "position_stage.hpp"

#include "lfc/common/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

PositionStage::PositionStage(const StageConfig& config)
    : cfg_(config), ctl_(config.gains.position, config.vehicle), descent_(config.descent) {
  hover_N_ = cfg_.vehicle.hover_thrust_N();
  max_thrust_N_ = 4.0 * cfg_.vehicle.max_motor_thrust_N();
  yaw_hold_rad_ = cfg_.reference.yaw_rad;
}

const AttitudeCommand& PositionStage::step(const ReferenceState& r, std::int64_t now_ns) noexcept {
  double dt_s = 0.01;
  if (r.mocap.valid_at_ns > last_valid_at_ns_ && last_valid_at_ns_ > 0) {
    dt_s = static_cast<double>(r.mocap.valid_at_ns - last_valid_at_ns_) * 1e-9;
  } else if (last_cycle_ns_ > 0) {
    dt_s = static_cast<double>(now_ns - last_cycle_ns_) * 1e-9;
  }
  dt_s = std::clamp(dt_s, 1e-3, 0.05);
  if (r.mocap.valid_at_ns > 0) last_valid_at_ns_ = r.mocap.valid_at_ns;
  last_cycle_ns_ = now_ns;

  const Eigen::Quaterniond q_now = eigq(r.mocap.q_WB);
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
      ctl_.update(sp, eig(r.mocap.pos_W_m), eig(r.mocap.vel_W_mps), dt_s);
      const control::PositionOutput& o = ctl_.output();
      c.armed = true;
      c.thrust_N = o.thrust_N;
      c.q_WB_des = arrq(o.q_WB_desired);
      c.force_W_N = arr(o.thrust_N * (o.q_WB_desired * Eigen::Vector3d::UnitZ()));
      c.saturated = o.tilt_limited || o.thrust_limited;
      c.roll_rad = o.roll_desired_rad;  // the controller's own angles of q_WB_des
      c.pitch_rad = o.pitch_desired_rad;
      c.yaw_rad = o.yaw_desired_rad;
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
      if (last_action_ != flight::Action::kLevelDescend) descent_.start(r.mocap.vel_W_mps[2], hover_N_);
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
  if (r.action != flight::Action::kTrack) {  // tracking took the controller's own angles
    const EulerZyx e = euler_zyx(eigq(c.q_WB_des));
    c.roll_rad = e.roll_rad;
    c.pitch_rad = e.pitch_rad;
    c.yaw_rad = e.yaw_rad;
  }
  last_action_ = r.action;
  c.thrust_fraction = std::clamp(c.thrust_N / max_thrust_N_, 0.0, 1.0);
  c.q_WB_mocap = r.mocap.q_WB;
  c.mocap_capture_ns = r.mocap.capture_stamp_ns;
  c.mocap_receive_ns = r.mocap.receive_ns;
  c.mocap_sent_realtime_ns = r.mocap.sent_realtime_ns;
  c.reference_generated_ns = r.generated_ns;
  c.seq = cmd_.seq + 1;
  c.stamp_ns = now_ns;
  cmd_ = c;
  return cmd_;
}

}  // namespace lfc::lfcd
