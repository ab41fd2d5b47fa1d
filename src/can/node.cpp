#include "lfc/can/node.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "lfc/common/clock.hpp"

namespace lfc::can {
namespace {

void check_range(const char* what, std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (v < lo || v > hi) {
    throw std::invalid_argument("DroneCanNodeConfig." + std::string(what) + " = " + std::to_string(v) +
                                " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

OutputMode parse_output_mode(std::string_view text) {
  if (text == "attitude") return OutputMode::attitude;
  if (text == "motors") return OutputMode::motors;
  throw std::invalid_argument("CAN output mode '" + std::string(text) + "' is not one of: attitude, motors");
}

std::vector<Filter> dronecan_node_filters() {
  std::vector<Filter> f;
  for (std::uint16_t dtid : {dronecan::NodeStatus::kDtid, dronecan::EscStatus::kDtid, dronecan::AhrsSolution::kDtid}) {
    // Bits 23..8 are the DTID; bit 7 (service frame) must be 0.
    f.push_back(Filter{static_cast<std::uint32_t>(dtid) << 8, 0x00FFFF80U});
  }
  return f;
}

const char* to_string(OutputMode m) noexcept { return m == OutputMode::attitude ? "attitude" : "motors"; }

DroneCanNode::DroneCanNode(Transport& transport, const DroneCanNodeConfig& config)
    : transport_(transport), config_(config), rx_(dronecan::kKnownTypes) {
  check_range("node_id", config.node_id, 1, dronecan::kMaxNodeId);
  check_range("command_priority", config.command_priority, 0, dronecan::kPriorityLowest);
  check_range("node_status_priority", config.node_status_priority, 0, dronecan::kPriorityLowest);
  check_range("node_status_period_ns", config.node_status_period_ns, 100'000'000, 1'000'000'000);
  check_range("link_check_period_ns", config.link_check_period_ns, 10'000'000, 10'000'000'000);
}

template <typename Msg>
IoStatus DroneCanNode::send_message(const Msg& m, std::uint8_t priority) noexcept {
  std::array<Frame, dronecan::kMaxTransferFrames> frames{};
  const std::uint8_t tid = tids_.next(Msg::kDtid);
  const std::size_t n = dronecan::encode_frames(m, priority, config_.node_id, tid, frames);
  if (n == 0) {
    ++stats_.tx_errors;
    return IoStatus::error;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const IoStatus s = transport_.send(frames[i]);
    if (s == IoStatus::ok) continue;
    if (s == IoStatus::would_block) {
      ++stats_.tx_would_block;
    } else if (s == IoStatus::link_down) {
      ++stats_.tx_link_down;
      link_suspect_ = true;
    } else {
      ++stats_.tx_errors;
    }
    return s;
  }
  ++stats_.tx_transfers;
  return IoStatus::ok;
}

IoStatus DroneCanNode::send_raw_command(std::span<const std::int16_t> cmd) noexcept {
  dronecan::RawCommand m;
  m.cmd_count = static_cast<std::uint8_t>(std::min(cmd.size(), m.cmd.size()));
  std::copy_n(cmd.begin(), m.cmd_count, m.cmd.begin());
  return send_message(m, config_.command_priority);
}

IoStatus DroneCanNode::send_attitude_setpoint(const dronecan::AttitudeSetpoint& sp) noexcept {
  return send_message(sp, config_.command_priority);
}

IoStatus DroneCanNode::send_stop(OutputMode mode, std::size_t esc_count) noexcept {
  if (mode == OutputMode::attitude) {
    dronecan::AttitudeSetpoint sp;  // armed = false, zero thrust
    return send_attitude_setpoint(sp);
  }
  dronecan::RawCommand m;  // all zeros
  m.cmd_count = static_cast<std::uint8_t>(std::min(esc_count, m.cmd.size()));
  return send_message(m, config_.command_priority);
}

IoStatus DroneCanNode::send_node_status(std::int64_t now_ns) noexcept {
  if (start_ns_ < 0) start_ns_ = now_ns;
  status_.uptime_sec = static_cast<std::uint32_t>((now_ns - start_ns_) / 1'000'000'000);
  return send_message(status_, config_.node_status_priority);
}

void DroneCanNode::set_status(std::uint8_t health, std::uint8_t mode, std::uint16_t vendor_specific_status_code) noexcept {
  status_.health = std::min<std::uint8_t>(health, 3);
  status_.mode = std::min<std::uint8_t>(mode, 7);
  status_.vendor_specific_status_code = vendor_specific_status_code;
}

void DroneCanNode::check_link() noexcept {
  const LinkEvent e = transport_.check_link();
  if (e != LinkEvent::none) {
    ++stats_.link_events;
    stats_.last_link_event = e;
  }
  link_suspect_ = transport_.link_state() != LinkState::up;
}

std::size_t DroneCanNode::poll(std::int64_t now_ns, int timeout_ms, std::size_t max_frames) noexcept {
  if (start_ns_ < 0) start_ns_ = now_ns;
  if (now_ns >= next_status_ns_) {
    (void)send_node_status(now_ns);
    next_status_ns_ = now_ns + config_.node_status_period_ns;
  }
  if (now_ns >= next_link_check_ns_) {
    check_link();
    // After a link error look again soon (50 ms), else at the configured period.
    next_link_check_ns_ = now_ns + (link_suspect_ ? std::min<std::int64_t>(config_.link_check_period_ns, 50'000'000)
                                                  : config_.link_check_period_ns);
  }
  std::size_t processed = 0;
  int wait = timeout_ms;
  // Kernel stamps are CLOCK_REALTIME: moved onto the caller's monotonic clock with one offset
  // per poll, and kept within the last second before now_ns (else now_ns is used).
  const std::int64_t real_minus_mono = lfc::realtime_now_ns() - lfc::mono_now_ns();
  while (processed < max_frames) {
    Frame f;
    const IoStatus s = transport_.receive(f, wait);
    wait = 0;
    if (s == IoStatus::ok) {
      std::int64_t rx_ns = now_ns;
      if (f.stamp_ns != 0) {
        const std::int64_t mono = f.stamp_ns - real_minus_mono;
        if (mono <= now_ns && mono > now_ns - 1'000'000'000) rx_ns = mono;
      }
      process_frame(f, rx_ns);
      ++processed;
      continue;
    }
    if (s == IoStatus::bus_event) {
      ++stats_.bus_events;
      ++processed;
      continue;
    }
    if (s == IoStatus::link_down) link_suspect_ = true;
    break;
  }
  return processed;
}

void DroneCanNode::process_frame(const Frame& frame, std::int64_t now_ns) noexcept {
  ++stats_.rx_frames;
  if (frame.extended && (frame.id & 0x7FU) == config_.node_id) {
    // Our own frames are not received (no CAN_RAW_RECV_OWN_MSGS): another node has our ID.
    ++stats_.rx_own_node_id;
  }
  if (rx_.accept(frame, now_ns) != dronecan::RxStatus::complete) return;
  const dronecan::RxTransfer& t = rx_.transfer();
  bool ok = false;
  switch (t.type->dtid) {
    case dronecan::NodeStatus::kDtid: {
      dronecan::NodeStatus m;
      ok = dronecan::decode(t.payload, m);
      if (ok) nodes_.update(t.src, m, now_ns);
      break;
    }
    case dronecan::EscStatus::kDtid: {
      dronecan::EscStatus m;
      ok = dronecan::decode(t.payload, m);
      if (ok) escs_.update(t.src, m, now_ns);
      break;
    }
    case dronecan::AhrsSolution::kDtid: {
      dronecan::AhrsSolution m;
      ok = dronecan::decode(t.payload, m);
      if (ok) {
        ahrs_ = m;
        ahrs_stamp_ns_ = now_ns;
        ahrs_src_ = t.src;
        ++ahrs_count_;
      }
      break;
    }
    default:
      // RawCommand / AttitudeSetpoint from another node: decodable, not consumed here.
      ok = true;
      break;
  }
  if (ok) {
    ++stats_.rx_transfers;
  } else {
    ++stats_.rx_decode_errors;
  }
}

}  // namespace lfc::can
