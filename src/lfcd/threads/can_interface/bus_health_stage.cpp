#include "bus_health_stage.hpp"

#include "lfc/lfcd/bus_freshness.hpp"

#include <algorithm>

namespace lfc::lfcd {

BusHealthStage::BusHealthStage(const StageConfig& config) : cfg_(config) {}

const BusHealth& BusHealthStage::step(const BusReadings& in, std::int64_t now_ns) noexcept {
  BusHealth& h = out_;
  h = BusHealth{};
  const std::int64_t ahrs_ns = in.ahrs_stamp_ns;
  h.ahrs_age_ns = ahrs_ns > 0 ? now_ns - ahrs_ns : -1;
  h.ahrs_stamp_ns = ahrs_ns;
  const bool fresh = ahrs_fresh(ahrs_ns, now_ns, cfg_.can.ahrs_timeout_ms);
  const auto& fc = in.nodes.entry(cfg_.can.fc_node_id);
  h.fc_node_online = fc.seen && static_cast<double>(now_ns - fc.last_ns) <= cfg_.can.node_offline_ms * 1e6;
  h.fc_health = fc.status.health;
  h.attitude_online = cfg_.output_mode == OutputMode::kAttitude
                          ? fresh && fc_usable(h.fc_node_online, fc.status.health)
                          : fresh;
  const std::size_t n = std::min(cfg_.can.esc_node_ids.size(), kMaxEscs);
  h.esc_count = static_cast<std::uint8_t>(n);
  bool all_online = n > 0;
  bool healthy = true;
  // Error counts may grow by esc_max_error_increase per second at most.
  const bool new_window = now_ns - err_window_start_ns_ >= 1'000'000'000;
  bool growing = false;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = in.escs.entry(i);
    EscReport& out = h.escs[i];
    out.esc_index = static_cast<std::uint8_t>(i);
    out.online = e.seen && static_cast<double>(now_ns - e.last_ns) <= cfg_.can.esc_status_timeout_ms * 1e6;
    out.error_count = e.status.error_count;
    out.rpm = e.status.rpm;
    out.voltage_V = e.status.voltage;
    out.current_A = e.status.current;
    out.temperature_K = e.status.temperature;
    out.power_rating_pct = e.status.power_rating_pct;
    out.age_ns = e.seen ? now_ns - e.last_ns : -1;
    all_online = all_online && out.online;
    const auto& node = in.nodes.entry(cfg_.can.esc_node_ids[i]);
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
  h.rx_malformed = in.rx_malformed;
  h.tx_failures = in.tx_failures;
  h.link_up = in.link_up;
  h.stamp_ns = now_ns;
  return h;
}

}  // namespace lfc::lfcd
