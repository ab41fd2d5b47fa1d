#include "can_interface.hpp"

#include "lfc/can/dronecan/frames.hpp"
#include "lfc/common/clock.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::lfcd {

CanInterface::CanInterface(const DaemonConfig& config, can::DroneCanNode& node,
                           rt::LatestValue<AttitudeCommand>& commands, rt::LatestValue<OutputOverride>& override_in,
                           rt::LatestValue<BusHealth>& health_out, StageQueue* stages)
    : cfg_(config),
      node_(node),
      commands_(commands),
      override_(override_in),
      health_(health_out),
      stages_(stages),
      attitude_(config.gains.attitude, config.vehicle),
      mixer_(config.vehicle) {}

void CanInterface::send_stop() noexcept {
  const auto mode = cfg_.output_mode == OutputMode::kMotors ? can::OutputMode::motors : can::OutputMode::attitude;
  node_.send_stop(mode, cfg_.can.esc_node_ids.size());
  stops_.fetch_add(1, std::memory_order_relaxed);
}

bool CanInterface::send_motors(const AttitudeCommand& c, double dt_s) noexcept {
  std::array<std::int16_t, kMaxEscs> raw{};
  const std::size_t n = std::min(cfg_.can.esc_node_ids.size(), kMaxEscs);
  if (c.idle) {
    for (std::size_t i = 0; i < n; ++i) raw[i] = static_cast<std::int16_t>(std::lround(cfg_.can.idle_command * 8191.0));
  } else {
    const auto& a = node_.ahrs();
    const auto q = dronecan::quat_ned_frd_to_enu_flu({a.orientation_xyzw[0], a.orientation_xyzw[1],
                                                      a.orientation_xyzw[2], a.orientation_xyzw[3]});
    const auto w = dronecan::vec_frd_to_flu({a.angular_velocity[0], a.angular_velocity[1], a.angular_velocity[2]});
    attitude_.update(Eigen::Quaterniond(q[3], q[0], q[1], q[2]), Eigen::Vector3d(w[0], w[1], w[2]), eigq(c.q_WB_des),
                     dt_s);
    mixer_.mix(c.thrust_N, attitude_.torque_B_Nm(), mix_);
    for (std::size_t i = 0; i < n && i < mix_.command.size(); ++i) {
      raw[i] = static_cast<std::int16_t>(std::lround(std::clamp(mix_.command[i], 0.0, 1.0) * 8191.0));
    }
  }
  return node_.send_raw_command(std::span<const std::int16_t>(raw.data(), n)) == can::IoStatus::ok;
}

void CanInterface::cycle(rt::CycleContext& ctx) noexcept {
  const std::int64_t now = mono_now_ns();
  node_.poll(now, 0, 64);
  const double dt_s = last_cycle_ns_ > 0 ? std::clamp(static_cast<double>(now - last_cycle_ns_) * 1e-9, 1e-4, 0.05)
                                         : 0.0025;
  last_cycle_ns_ = now;
  OutputOverride ov;
  (void)override_.read(ov);
  AttitudeCommand c;
  const bool have = commands_.read(c) > 0;
  bool sent = false;
  if (ov.kill || ov.shutdown || !have || !c.armed) {
    send_stop();
    attitude_.reset();
    sent = true;
  } else if (cfg_.output_mode == OutputMode::kAttitude) {
    const double thrust = c.idle ? cfg_.can.idle_command : c.thrust_fraction;
    const auto sp = dronecan::attitude_setpoint_from_enu_flu(true, c.roll_rad, c.pitch_rad, c.yaw_rad,
                                                             dronecan::AttitudeSetpoint::kYawModeAngle, thrust);
    sent = node_.send_attitude_setpoint(sp) == can::IoStatus::ok;
  } else {
    sent = send_motors(c, dt_s);
  }
  const std::int64_t written_ns = mono_now_ns();  // the transfer's last write() returned
  if (sent) sent_.fetch_add(1, std::memory_order_relaxed);
  // Only the first command built on a new mocap sample measures the chain (commands from the
  // generator's timeout cycles reuse an old sample and would count its age).
  if (have && c.seq != last_seq_) {
    last_seq_ = c.seq;
    if (sent && c.mocap_receive_ns > last_mocap_ns_) {
      latency_.record(written_ns - c.mocap_receive_ns);
      if (stages_ != nullptr) {
        (void)stages_->try_push(StageStamps{c.mocap_sent_realtime_ns, c.mocap_receive_ns, c.reference_generated_ns,
                                            c.position_done_ns, written_ns});
      }
    }
    if (c.mocap_receive_ns > last_mocap_ns_) last_mocap_ns_ = c.mocap_receive_ns;
  }
  update_health(now);
  if (have) ctx.input_stamp_ns = c.stamp_ns;
}

void CanInterface::update_health(std::int64_t now_ns) noexcept {
  BusHealth h;
  const std::int64_t ahrs_ns = node_.ahrs_stamp_ns();
  h.ahrs_age_ns = ahrs_ns > 0 ? now_ns - ahrs_ns : -1;
  h.ahrs_stamp_ns = ahrs_ns;
  const bool ahrs_fresh = ahrs_ns > 0 && static_cast<double>(now_ns - ahrs_ns) <= cfg_.can.ahrs_timeout_ms * 1e6;
  const auto& fc = node_.nodes().entry(cfg_.can.fc_node_id);
  h.fc_node_online = fc.seen && static_cast<double>(now_ns - fc.last_ns) <= cfg_.can.node_offline_ms * 1e6;
  h.fc_health = fc.status.health;
  h.attitude_online = cfg_.output_mode == OutputMode::kAttitude
                          ? ahrs_fresh && h.fc_node_online && fc.status.health < dronecan::NodeStatus::kHealthCritical
                          : ahrs_fresh;
  const std::size_t n = std::min(cfg_.can.esc_node_ids.size(), kMaxEscs);
  h.esc_count = static_cast<std::uint8_t>(n);
  bool all_online = n > 0;
  bool healthy = true;
  // Error counts may grow by esc_max_error_increase per second at most.
  const bool new_window = now_ns - err_window_start_ns_ >= 1'000'000'000;
  bool growing = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = node_.escs().entry(i);
    EscHealth& out = h.escs[i];
    out.online = e.seen && static_cast<double>(now_ns - e.last_ns) <= cfg_.can.esc_status_timeout_ms * 1e6;
    out.error_count = e.status.error_count;
    out.rpm = e.status.rpm;
    out.voltage_V = e.status.voltage;
    out.current_A = e.status.current;
    out.temperature_K = e.status.temperature;
    out.power_rating_pct = e.status.power_rating_pct;
    out.age_ns = e.seen ? now_ns - e.last_ns : -1;
    all_online = all_online && out.online;
    const auto& node = node_.nodes().entry(cfg_.can.esc_node_ids[i]);
    if (node.seen && node.status.health >= dronecan::NodeStatus::kHealthError) healthy = false;
    if (e.status.error_count > err_base_[i] + cfg_.can.esc_max_error_increase) growing = true;
    if (new_window) err_base_[i] = e.status.error_count;
  }
  if (new_window) {
    errors_growing_ = growing;
    err_window_start_ns_ = now_ns;
  } else {
    errors_growing_ = errors_growing_ || growing;
  }
  h.escs_online = all_online;
  h.escs_healthy = healthy && !errors_growing_;
  h.rx_malformed = node_.rx_stats().malformed();
  h.tx_failures = node_.stats().tx_would_block + node_.stats().tx_link_down + node_.stats().tx_errors;
  h.link_up = node_.transport().link_state() == can::LinkState::up;
  h.stamp_ns = now_ns;
  health_.write(h);
}

}  // namespace lfc::lfcd
