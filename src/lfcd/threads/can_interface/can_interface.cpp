#include "can_interface.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/lfcd/bus_freshness.hpp"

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
      output_(config),
      health_stage_(config) {}

void CanInterface::send_stop() noexcept {
  const auto mode = cfg_.output_mode == OutputMode::kMotors ? can::OutputMode::motors : can::OutputMode::attitude;
  node_.send_stop(mode, cfg_.can.esc_node_ids.size());
  stops_.fetch_add(1, std::memory_order_relaxed);
}

bool CanInterface::send(const OutputDecision& d) noexcept {
  switch (d.send) {
    case OutputDecision::Send::kStop:
      send_stop();
      return true;
    case OutputDecision::Send::kAttitudeSetpoint:
      return node_.send_attitude_setpoint(d.setpoint) == can::IoStatus::ok;
    case OutputDecision::Send::kRawCommand:
      return node_.send_raw_command(std::span<const std::int16_t>(d.raw.data(), d.raw_count)) == can::IoStatus::ok;
  }
  return false;
}

void CanInterface::cycle(rt::CycleContext& ctx) noexcept {
  const std::int64_t now = ctx.woke_ns;
  node_.poll(now, 0, 64);
  OutputInputs in;
  (void)override_.read(in.override);
  AttitudeCommand c;
  const bool have = commands_.read(c) > 0;
  if (have) in.command = &c;
  const std::int64_t ahrs_ns = node_.ahrs_stamp_ns();
  if (ahrs_fresh(ahrs_ns, now, cfg_.can.ahrs_timeout_ms)) in.ahrs = &node_.ahrs();
  const OutputDecision& d = output_.step(in, now);
  if (d.attitude_source == AttitudeSource::kMocap) mocap_attitude_cycles_.fetch_add(1, std::memory_order_relaxed);
  const bool sent = send(d);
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
  const can::NodeStats& s = node_.stats();
  const BusReadings readings{node_.nodes(),      node_.escs(), node_.ahrs_stamp_ns(), node_.rx_stats().malformed(),
                             s.tx_would_block + s.tx_link_down + s.tx_errors,
                             node_.transport().link_state() == can::LinkState::up};
  health_.write(health_stage_.step(readings, now));
  if (have) ctx.input_stamp_ns = c.stamp_ns;
}

}  // namespace lfc::lfcd
