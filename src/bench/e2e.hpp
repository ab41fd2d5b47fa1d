#pragma once
// Stage B, the daemon end to end: a second publisher process writes PoseStamped on lfcd's mocap
// topic (send stamps logged, CLOCK_REALTIME); lfcd runs its four RT threads; a raw CAN socket on
// lfcd's interface stamps every frame with the kernel's receive time (CLOCK_REALTIME). lfcd,
// disarmed, answers every mocap sample with one stop transfer (its CAN thread is woken by the
// position loop, attitude mode), so the first frame received after send i and before send i+1
// is sample i's command: e2e_i = rx - send_i. A sample without such a frame counts as unmatched.
// Limits: a response slower than the mocap period is attributed to the next sample (the tail is
// underestimated; `unmatched` says how often); per-stage stamps inside lfcd are not published by
// the daemon, so only the end-to-end figure comes from here.
//
// Threading: CanStamper owns one receiving thread; stamps are read after stop().

#include "histogram.hpp"
#include "process.hpp"
#include "report.hpp"

#include "lfc/can/socketcan.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace lfc::bench {

class CanStamper {
 public:
  /// Opens `interface` (throws lfc::can::CanError naming it when there is no such interface or
  /// no SocketCAN in the kernel). Room for `capacity` stamps, allocated here.
  CanStamper(const std::string& interface, std::size_t capacity);
  ~CanStamper();
  CanStamper(const CanStamper&) = delete;
  CanStamper& operator=(const CanStamper&) = delete;
  CanStamper(CanStamper&&) = delete;
  CanStamper& operator=(CanStamper&&) = delete;

  void start();
  void stop() noexcept;
  void set_recording(bool on) noexcept { recording_.store(on, std::memory_order_release); }
  /// Kernel receive stamps (CLOCK_REALTIME ns) of the frames taken while recording; after stop().
  [[nodiscard]] const std::vector<std::int64_t>& stamps() const noexcept { return stamps_; }
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_.load(); }

 private:
  void loop() noexcept;
  can::Socket socket_;
  std::vector<std::int64_t> stamps_;
  std::atomic<bool> recording_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

/// Reads the publisher's "s NS" lines (its send stamps) from `path`. Throws std::runtime_error
/// naming the file and line when it is missing or malformed.
std::vector<std::int64_t> read_send_stamps(const std::string& path);

/// Pairs each send with the first receive in [send_i, send_{i+1}) (both sorted ascending) and
/// adds rx - send to `into`. Returns the number of sends without a receive.
std::uint64_t match_e2e(const std::vector<std::int64_t>& sends, const std::vector<std::int64_t>& receives,
                        UsHistogram& into);

struct DaemonStageConfig {
  std::string lfcd;           // the lfcd binary
  std::string lfcd_config;    // its --config
  std::string self_exe;       // this binary (for `lfc-bench publish`)
  std::string tmpdir;         // logs and stamp files
  std::string can_interface;  // lfcd's can.interface
  std::string qos_file;
  std::string mocap_topic;    // lfcd's dds.mocap.topic
  int domain = 0;             // lfcd's dds.domain_id
};

/// lfcd, its mocap publisher and the CAN receiver for the run. Not RT-safe; orchestrator only.
class DaemonStage {
 public:
  /// Opens the CAN socket, starts lfcd and the publisher (paused) and waits for lfcd to come up
  /// (throws std::runtime_error with the tail of lfcd's log when it does not).
  explicit DaemonStage(const DaemonStageConfig& cfg);
  DaemonStage(const DaemonStage&) = delete;
  DaemonStage& operator=(const DaemonStage&) = delete;
  DaemonStage(DaemonStage&&) = delete;
  DaemonStage& operator=(DaemonStage&&) = delete;
  ~DaemonStage();

  /// One stage-B slice: publishes for slice_ms, records CAN stamps and lfcd's CPU time.
  void run_slice(std::int64_t slice_ms);
  /// Stops lfcd and the publisher; fills r.e2e, r.daemon_* and r.can_backend.
  void finish(Results& r);

 private:
  [[nodiscard]] std::string log_tail() const;
  DaemonStageConfig cfg_;
  CanStamper stamper_;
  std::unique_ptr<Child> lfcd_;
  std::unique_ptr<Child> publisher_;
  double cpu_s_ = 0.0;
  double wall_s_ = 0.0;
};

}  // namespace lfc::bench
