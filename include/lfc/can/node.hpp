#pragma once
// lfc::can::DroneCanNode: the pieces of a DroneCAN node that lfc's CAN thread composes, over
// one Transport (a SocketCAN Socket, or a MemoryBus endpoint in lfcd's benchmark mode):
//   - NodeStatus broadcast at 1 Hz (uptime, health, mode) from poll();
//   - esc.RawCommand (output mode "motors") and lfc.AttitudeSetpoint (output mode "attitude")
//     with their own transfer-ID counters;
//   - send_stop(): the explicit stop (RawCommand of zeros / a disarmed AttitudeSetpoint) that
//     is sent when disarmed or killed, never relying on the ESCs' own command timeout;
//   - received frames reassembled and decoded into the node tracker (offline after 3 s), the
//     ESC status tracker (offline after 1200 ms) and the latest ahrs.Solution;
//   - the link monitored (Transport::check_link) a few times a second and right after a link
//     error, so a re-created interface is reopened.
//
// Threading: owned and called by one thread (the CAN thread); not thread-safe. Hand results to
// other threads through the project's latest-value buffers.
// RT-safety: everything but the constructor is RT-safe: no allocation, no locks, no logging,
// no exceptions; bounded work per call. The constructor validates the config and throws
// std::invalid_argument naming the field and its range.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "lfc/can/dronecan/messages.hpp"
#include "lfc/can/dronecan/trackers.hpp"
#include "lfc/can/dronecan/transfer.hpp"
#include "lfc/can/socketcan.hpp"
#include "lfc/can/transport.hpp"

namespace lfc::can {

/// Which command the CAN interface sends (config key, see docs/dronecan.md).
enum class OutputMode : std::uint8_t {
  attitude,  ///< lfc.AttitudeSetpoint to the flight controller's attitude loop
  motors,    ///< esc.RawCommand to the ESCs; lfc runs the attitude loop from ahrs.Solution
};
/// "attitude" / "motors"; throws std::invalid_argument naming the allowed values. Not RT-safe.
OutputMode parse_output_mode(std::string_view text);
const char* to_string(OutputMode m) noexcept;

/// Kernel receive filters for the message types DroneCanNode consumes (NodeStatus,
/// esc.Status, ahrs.Solution; message frames only), for SocketOptions::filters: a busy bus's
/// other traffic then never reaches the CAN thread. Not RT-safe (allocates; start-up).
std::vector<Filter> dronecan_node_filters();

struct DroneCanNodeConfig {
  std::uint8_t node_id = 100;                        ///< 1..127, unique on the bus
  std::uint8_t command_priority = dronecan::kPriorityHighest;   ///< RawCommand / AttitudeSetpoint, 0..31
  std::uint8_t node_status_priority = dronecan::kPriorityLow;   ///< 0..31
  std::int64_t node_status_period_ns = 1'000'000'000;           ///< 0.1..1 s (spec: at most 1 s)
  std::int64_t link_check_period_ns = 500'000'000;              ///< 10 ms..10 s
};

/// Counters for logging and health checks (read by the owner thread).
struct NodeStats {
  std::uint32_t tx_transfers = 0;       ///< transfers fully handed to the kernel
  std::uint32_t tx_would_block = 0;     ///< transfers not (fully) sent: transmit queue full
  std::uint32_t tx_link_down = 0;       ///< transfers not sent: interface down or gone
  std::uint32_t tx_errors = 0;          ///< other send failures
  std::uint32_t rx_frames = 0;
  std::uint32_t rx_transfers = 0;       ///< completed transfers of known types
  std::uint32_t rx_decode_errors = 0;   ///< completed transfers whose payload did not decode
  std::uint32_t rx_own_node_id = 0;     ///< frames from another node using this node's ID (conflict)
  std::uint32_t bus_events = 0;         ///< error frames received
  std::uint32_t link_events = 0;        ///< check_link() results other than none
  LinkEvent last_link_event = LinkEvent::none;
};

class DroneCanNode {
 public:
  /// `transport` must outlive the node. Throws std::invalid_argument on a bad config.
  DroneCanNode(Transport& transport, const DroneCanNodeConfig& config);
  DroneCanNode(const DroneCanNode&) = delete;
  DroneCanNode& operator=(const DroneCanNode&) = delete;
  DroneCanNode(DroneCanNode&&) = delete;
  DroneCanNode& operator=(DroneCanNode&&) = delete;

  /// Sends esc.RawCommand with `cmd` (at most 20 values, each saturated to [-8192, 8191]).
  /// Returns ok when every frame was queued. RT-safe.
  IoStatus send_raw_command(std::span<const std::int16_t> cmd) noexcept;
  /// Sends lfc.AttitudeSetpoint. RT-safe.
  IoStatus send_attitude_setpoint(const dronecan::AttitudeSetpoint& sp) noexcept;
  /// The explicit stop: `esc_count` zeros as RawCommand (motors) or a disarmed setpoint with
  /// zero thrust (attitude). Send it on every cycle while disarmed or killed. RT-safe.
  IoStatus send_stop(OutputMode mode, std::size_t esc_count) noexcept;
  /// Sends NodeStatus now (poll() does it at the configured period). RT-safe.
  IoStatus send_node_status(std::int64_t now_ns) noexcept;

  /// One housekeeping step: NodeStatus when due, link check when due or after a link error,
  /// then up to `max_frames` received frames processed. The first receive waits up to
  /// `timeout_ms` (0: do not wait), the rest do not wait. Returns frames processed. RT-safe.
  std::size_t poll(std::int64_t now_ns, int timeout_ms = 0, std::size_t max_frames = 64) noexcept;
  /// Feeds one received frame received at `now_ns` (poll() calls it with the kernel receive
  /// time moved onto the monotonic clock; tests and replay may call it directly). RT-safe.
  void process_frame(const Frame& frame, std::int64_t now_ns) noexcept;

  /// Health / mode reported in NodeStatus (saturated to 2 / 3 bits). RT-safe.
  void set_status(std::uint8_t health, std::uint8_t mode, std::uint16_t vendor_specific_status_code = 0) noexcept;

  [[nodiscard]] const dronecan::NodeTracker& nodes() const noexcept { return nodes_; }
  [[nodiscard]] const dronecan::EscStatusTracker& escs() const noexcept { return escs_; }
  /// Latest ahrs.Solution and its receive time (lfc::mono_now_ns clock: the kernel's receive
  /// stamp when the transport stamps frames, else the poll time; 0 = none yet).
  [[nodiscard]] const dronecan::AhrsSolution& ahrs() const noexcept { return ahrs_; }
  [[nodiscard]] std::int64_t ahrs_stamp_ns() const noexcept { return ahrs_stamp_ns_; }
  [[nodiscard]] std::uint8_t ahrs_src() const noexcept { return ahrs_src_; }
  [[nodiscard]] std::uint32_t ahrs_count() const noexcept { return ahrs_count_; }
  [[nodiscard]] const NodeStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const dronecan::RxStats& rx_stats() const noexcept { return rx_.stats(); }
  [[nodiscard]] const DroneCanNodeConfig& config() const noexcept { return config_; }
  [[nodiscard]] Transport& transport() noexcept { return transport_; }

 private:
  template <typename Msg>
  IoStatus send_message(const Msg& m, std::uint8_t priority) noexcept;
  void check_link() noexcept;

  Transport& transport_;
  DroneCanNodeConfig config_;
  dronecan::TransferIdCounters tids_;
  dronecan::Reassembler rx_;
  dronecan::NodeTracker nodes_;
  dronecan::EscStatusTracker escs_;
  dronecan::AhrsSolution ahrs_{};
  std::int64_t ahrs_stamp_ns_ = 0;
  std::uint8_t ahrs_src_ = 0;
  std::uint32_t ahrs_count_ = 0;
  dronecan::NodeStatus status_{};
  std::int64_t start_ns_ = -1;
  std::int64_t next_status_ns_ = 0;
  std::int64_t next_link_check_ns_ = 0;
  bool link_suspect_ = false;
  NodeStats stats_{};
};

}  // namespace lfc::can
