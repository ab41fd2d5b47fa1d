#pragma once
// BusHealthStage: the bus as the CAN interface reports it (BusHealth), judged as a pure step from
// the DroneCAN node's trackers; the shell (can_interface.hpp) publishes it.
//
//   ahrs fresh        the last ahrs.Solution is within can.ahrs_timeout_ms
//   fc_node_online    the flight controller's (can.fc_node_id) NodeStatus within can.node_offline_ms
//   attitude_online   attitude mode: ahrs fresh, FC node online and its health below CRITICAL;
//                     motors mode: ahrs fresh
//   ESC i online      its esc.Status within can.esc_status_timeout_ms
//   escs_healthy      no ESC node reports health ERROR or worse, and no ESC's error count grew by
//                     more than can.esc_max_error_increase within one 1 s window (a window with
//                     growth stays unhealthy until the next window ends without)
//
// Threading: one caller. RT-safe: no allocation, locks, I/O or clock reads.

#include "lfc/can/dronecan/trackers.hpp"
#include "lfc/lfcd/stage_config.hpp"
#include "lfc/lfcd/shared_state.hpp"

#include <array>
#include <cstdint>

namespace lfc::lfcd {

/// What the node has seen, at the step's time.
struct BusReadings {
  const dronecan::NodeTracker& nodes;
  const dronecan::EscStatusTracker& escs;
  std::int64_t ahrs_stamp_ns = 0;  ///< receive time of the last ahrs.Solution (0 = none)
  std::uint32_t rx_malformed = 0;
  std::uint32_t tx_failures = 0;   ///< would-block + link-down + other send errors, cumulative
  bool link_up = true;
};

class BusHealthStage {
 public:
  explicit BusHealthStage(const StageConfig& config);
  /// The report at now_ns (CLOCK_MONOTONIC). Valid until the next step. RT-safe.
  const BusHealth& step(const BusReadings& in, std::int64_t now_ns) noexcept;

 private:
  const StageConfig& cfg_;
  BusHealth out_{};
  std::array<std::uint32_t, kMaxEscs> err_base_{};
  std::int64_t err_window_start_ns_ = 0;
  bool errors_growing_ = false;
};

}  // namespace lfc::lfcd
