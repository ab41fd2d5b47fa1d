#pragma once
// Stage B, the daemon end to end: a second publisher process writes PoseStamped on lfcd's mocap
// topic (send stamps logged, CLOCK_REALTIME); lfcd runs its four RT threads and writes per-stage
// stamps (lfcd --stage-stamps); the CAN side is one of three backends:
//   socketcan  lfcd on its can.interface (vcan0, can0); a raw CAN socket here stamps every frame
//              with the kernel's receive time (CLOCK_REALTIME);
//   udp_multicast  lfcd on its can.interface mcast:B (any kernel); a member of the same DroneCAN
//              UDP multicast bus here stamps every datagram with the kernel's receive time
//              (SO_TIMESTAMPNS, CLOCK_REALTIME);
//   memory     (a kernel without CAN, or --can-backend memory) lfcd --can-backend memory: its
//              CAN interface on lfc::can::MemoryBus, whose far end inside lfcd writes the bus's
//              receive stamp of every frame (CLOCK_REALTIME, at enqueue, as the kernel stamps a
//              vcan frame) into the stage file.
// lfcd, disarmed, answers every mocap sample with one stop transfer (its CAN thread is woken by
// the position loop, attitude mode), so the first command transfer completed after send i and
// before send i+1 is sample i's command: e2e_i = rx - send_i (stages.hpp; a sample without one
// counts as unmatched). The per-stage breakdown comes from lfcd's records (stages.hpp).
// Flying (DaemonStageConfig::vehicle, lfc-bench --vehicle; flight.hpp): lfc-sim is the vehicle on
// lfcd's bus and the mocap system; lfcd is armed and in MISSION for the whole run, answering each
// pose with an AttitudeSetpoint, and the send stamps are lfc-sim's (--mocap-stamps). The vehicle
// flies between the slices too (a mission cannot pause): only the sends, records and CAN stamps
// inside the stage-B slices are counted, and the other stages run beside a flying lfcd.
// Limits: a response slower than the mocap period is attributed to the next sample in the e2e
// pairing (the tail is underestimated; `unmatched` says how often; the stage records are exact).
//
// Threading: CanStamper owns one receiving thread; stamps are read after stop().

#include "us_histogram.hpp"
#include "flight.hpp"
#include "process.hpp"
#include "report.hpp"
#include "stages.hpp"

#include "lfc/can/bus_name.hpp"
#include "lfc/can/transport.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace lfc::bench {

class CanStamper {
 public:
  /// Opens the bus `interface` names (lfc/can/open_transport.hpp; throws lfc::can::CanError
  /// naming it when there is no such interface, no SocketCAN in the kernel, or a bad multicast
  /// address). Room for `capacity` stamps, allocated here.
  CanStamper(const std::string& interface, const can::MulticastOptions& mcast, std::size_t capacity);
  ~CanStamper();
  CanStamper(const CanStamper&) = delete;
  CanStamper& operator=(const CanStamper&) = delete;
  CanStamper(CanStamper&&) = delete;
  CanStamper& operator=(CanStamper&&) = delete;

  void start();
  void stop() noexcept;
  void set_recording(bool on) noexcept { recording_.store(on, std::memory_order_release); }
  /// Kernel receive stamps (CLOCK_REALTIME ns) of the command-transfer ends taken while
  /// recording (stages.hpp: is_command_transfer_end), sorted; after stop().
  [[nodiscard]] const std::vector<std::int64_t>& stamps() const noexcept { return stamps_; }
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_.load(); }

 private:
  void loop() noexcept;
  std::unique_ptr<can::Transport> bus_;
  std::vector<std::int64_t> stamps_;
  std::atomic<bool> recording_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

/// Reads the publisher's "s NS" lines (its send stamps) from `path`. Throws std::runtime_error
/// naming the file and line when it is missing or malformed.
std::vector<std::int64_t> read_send_stamps(const std::string& path);

/// Whether this kernel has SocketCAN: false only when socket(PF_CAN) fails with EAFNOSUPPORT.
bool kernel_has_can() noexcept;

enum class CanBackend { socketcan, udp_multicast, memory };
const char* to_string(CanBackend b) noexcept;

struct DaemonStageConfig {
  std::string lfcd;           // the lfcd binary
  std::string lfcd_config;    // its --config
  std::string self_exe;       // this binary (for `lfc-bench publish`)
  std::string tmpdir;         // logs and stamp files
  CanBackend backend = CanBackend::socketcan;
  std::string can_interface;  // lfcd's can.interface (socketcan, udp_multicast)
  can::MulticastOptions mcast;  // lfcd's can.mcast_interface / mcast_ttl (udp_multicast)
  std::string qos_file;
  std::string mocap_topic;    // lfcd's dds.mocap.topic
  int domain = 0;             // lfcd's dds.domain_id
  std::string enclave;        // the mocap publisher's DDS Security enclave ("" = none)
  // Flying (not memory): lfc-sim binary ("" = lfcd disarmed, fed by the benchmark's publisher),
  // its base config, the lfc-topic binary that commands the flight, lfcd's mission_duration_s.
  std::string vehicle;
  std::string vehicle_config;
  std::string topic_tool;
  double mission_s = 0.0;
};

/// lfcd, its mocap publisher and the CAN receiver for the run. Not RT-safe; orchestrator only.
class DaemonStage {
 public:
  /// Opens the CAN bus (socketcan, udp_multicast), starts lfcd with --can-backend and --stage-stamps and the
  /// publisher (paused) and waits for lfcd to come up; flying, starts lfc-sim and the command
  /// session instead of the publisher and flies lfcd into MISSION
  /// (throws std::runtime_error with the tail of lfcd's log when it does not).
  explicit DaemonStage(const DaemonStageConfig& cfg);
  DaemonStage(const DaemonStage&) = delete;
  DaemonStage& operator=(const DaemonStage&) = delete;
  DaemonStage(DaemonStage&&) = delete;
  DaemonStage& operator=(DaemonStage&&) = delete;
  ~DaemonStage();

  /// One stage-B slice: publishes for slice_ms, records CAN stamps and lfcd's CPU time.
  void run_slice(std::int64_t slice_ms);
  /// Stops lfcd and the publisher; fills r.e2e, r.e2e_stages, r.daemon_* and r.can_backend*.
  void finish(Results& r);

 private:
  [[nodiscard]] std::string log_tail() const;
  [[nodiscard]] bool flying() const noexcept { return !cfg_.vehicle.empty(); }
  void start_flight();
  /// Waits up to timeout_ms until lfcd's log has more than `seen` lines containing `needle`,
  /// while lfcd (and lfc-sim) run; true when it came.
  bool wait_log(const std::string& needle, int timeout_ms, std::size_t seen = 0);
  void land(Results& r);
  DaemonStageConfig cfg_;
  FlightConfigs flight_;
  std::unique_ptr<CommandSession> session_;
  std::unique_ptr<Child> sim_;
  std::vector<std::pair<std::int64_t, std::int64_t>> send_windows_;  // [start, end of sending] per slice
  std::string flight_note_;     // how the flight went (flying only)
  std::string left_mission_;    // lfcd's transition out of MISSION, if one came during the run
  std::unique_ptr<CanStamper> stamper_;  // socketcan and udp_multicast
  std::vector<std::pair<std::int64_t, std::int64_t>> windows_;  // recording windows, CLOCK_REALTIME
  std::unique_ptr<Child> lfcd_;
  std::unique_ptr<Child> publisher_;
  double cpu_s_ = 0.0;
  double wall_s_ = 0.0;
};

}  // namespace lfc::bench
