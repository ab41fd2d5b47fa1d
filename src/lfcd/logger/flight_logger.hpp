#pragma once
// lfcd's onboard flight logger: one MCAP file per flight (lfc::mcap, rosbag2's ros2 profile:
// ROS topic names, offered_qos_profiles, ros2idl schemas, zstd chunks with indexes), from
// logging.pre_arm_s before arming to logging.post_disarm_s after disarming, in logging.folder.
//
// What it logs: every sample of the daemon's DDS endpoints, as a dds::SampleTap on the
// participant: each topic lfcd publishes at the rate it publishes (odom, pose, reference,
// setpoint, mode: every transition and failsafe with its reason; health: the RT threads'
// deadline statistics, CAN nodes, ESCs, mocap counters; command_ack) and each sample it takes
// (the mocap poses, the commands, obstacles).
//
// Threading and real time: on_sample() runs on the thread that published or took the sample,
// the mocap input's RT thread included. It claims a slot of a bounded lock-free SPSC queue
// (rt::SpscQueue::try_claim, one queue, a "lane", per producing thread), serialises the sample
// (CDR) straight into it, stamps it and commits it, no copy: no allocation, lock, system call beyond clock_gettime,
// exception or I/O. A full queue drops the sample and counts it; a sample larger than a slot is
// counted too. The logger's own thread (not RT, started by start()) drains the lanes every
// 20 ms, keeps the last pre_arm_s in memory while disarmed, and writes the file while armed.
//
// Failure: a folder that cannot be made or written, a full disk (writes fail, or less than
// min_free_mb free at a file's start), a file that cannot be closed: a warning naming the file
// and the reason, the logging stops for that flight (tried again at the next arming), the daemon
// flies on. Construction validates nothing beyond the config (done at load time).

#include "lfc/dds/sample_tap.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/common/json.hpp"
#include "lfc/mcap/mcap.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/spsc_queue.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <atomic>
#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace lfc::lfcd {

/// One serialised sample on its way to the logger thread.
struct LogSample {
  static constexpr std::size_t kMaxBytes = 2048;  ///< CDR with its header; Odometry is ~700
  std::int64_t stamp_ns = 0;  ///< CLOCK_REALTIME at the hand-over (the MCAP log time)
  std::uint16_t stream = 0;
  std::uint32_t size = 0;
  std::array<std::uint8_t, kMaxBytes> bytes{};
};

class FlightLogger final : public dds::SampleTap {
 public:
  FlightLogger(const DaemonConfig& config, rt::LatestValue<ReferenceState>& reference);
  ~FlightLogger() override;
  FlightLogger(const FlightLogger&) = delete;
  FlightLogger& operator=(const FlightLogger&) = delete;
  FlightLogger(FlightLogger&&) = delete;
  FlightLogger& operator=(FlightLogger&&) = delete;

  int attach(const std::string& topic, const std::string& type_name, bool writer, const EndpointQos& qos) override;
  void on_sample(int id, const void* sample) noexcept override;

  /// Starts the logger thread. Not RT-safe.
  void start();
  /// Drains what is queued, closes the open file (summary and all) and joins. Not RT-safe.
  void stop();
  /// Per topic: handed over, dropped (queue full, too large), logged, outside any flight; the
  /// files written. For the run's statistics file. After stop().
  [[nodiscard]] json::Json summary() const;

  enum class Lane : std::uint8_t { kMocap, kTelemetry, kCommand };
  static constexpr std::size_t kLanes = 3;
  static constexpr std::size_t kMaxStreams = 32;

 private:
  struct Stream;
  struct Pending {
    std::int64_t stamp_ns;
    std::uint16_t stream;
    std::vector<std::uint8_t> bytes;
  };
  struct LaneState;
  void loop();
  void drain(std::int64_t now_ns);
  void take(const LogSample& s);
  void write(std::uint16_t stream, std::int64_t stamp_ns, const std::uint8_t* data, std::size_t size);
  void open_file();
  void close_file();
  void fail(const std::string& what);
  void apply_retention();

  const DaemonConfig& cfg_;
  rt::LatestValue<ReferenceState>& reference_;
  std::vector<std::unique_ptr<Stream>> streams_;  // filled by attach() at start-up only
  std::array<std::unique_ptr<LaneState>, kLanes> lanes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;

  // Logger thread only.
  enum class Phase : std::uint8_t { kIdle, kFlying, kTrailing, kStopped };
  Phase phase_ = Phase::kIdle;
  std::deque<Pending> before_arming_;
  std::int64_t trail_until_ns_ = 0;
  std::unique_ptr<mcap::Writer> file_;
  std::vector<std::uint16_t> channel_of_;  // stream -> channel in file_
  std::string flight_name_;
  int part_ = 0;
  std::vector<std::string> files_;
  std::vector<std::string> failures_;
};

}  // namespace lfc::lfcd
