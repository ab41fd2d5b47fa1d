#pragma once
// Stage A, the bare DDS hop: a publisher PROCESS writes geometry_msgs/msg/PoseStamped at a fixed
// rate, stamping header.stamp with CLOCK_REALTIME just before write(); a subscriber in the
// benchmark process waits on a WaitSet (as lfcd's mocap input does), takes, and stamps
// CLOCK_REALTIME right after take. Both use the daemon's QoS profile file, participant profile
// and the lfc_stream_writer/_reader profiles (best effort, keep last 1) on the daemon's domain,
// so the transport (shared memory or UDP loopback, whatever the profile selects) is the daemon's.
// CLOCK_REALTIME is system-wide on one host: the difference is the one-way hop.
//
// The publisher is controlled through its stdin, one character per command:
//   'r' resume publishing   'p' pause   'q' (or EOF) quit
// It prints "sent N" on stdout when it ends (and, with log_stamps, one "s NS" line per sample).
//
// Threading: the subscriber owns one lfc::rt::RtThread set up from the mocap thread's
// ThreadConfig (the same SCHED_FIFO priority, CPUs, stack, memory lock: the daemon's one RT
// set-up path) whose waiting body waits on the reader's WaitSet; its histogram is read after
// stop(). Nothing here is used inside lfcd.

#include "us_histogram.hpp"

#include "lfc/dds/entities.hpp"
#include "lfc/rt/thread.hpp"

#include "lfc/dds/sample_waiter.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace lfc::bench {

struct PublisherArgs {
  int domain_id = 0;
  std::string qos_file;
  std::string topic;
  double rate_hz = 100.0;
  bool start_paused = true;
  int match_timeout_ms = 15000;
  bool log_stamps = false;  // print every send stamp as "s NS" when it ends (stage B)
  std::string enclave;      // DDS Security enclave ("" = none), the run's dds.security.enclave
};

/// `lfc-bench publish ...`: runs the publisher until 'q' or EOF on stdin. Returns the exit code
/// (0, or 1 when no reader matched within the timeout). Throws lfc::dds::DdsError at start-up.
int run_publisher(const PublisherArgs& args);

class HopSubscriber {
 public:
  /// Creates the reader on `topic` and the thread from `thread` (lfcd's mocap_input config; run
  /// in event mode whatever it says). Throws lfc::dds::DdsError, std::invalid_argument.
  HopSubscriber(dds::Participant& p, const std::string& topic, const rt::ThreadConfig& thread, std::int64_t limit_us);
  ~HopSubscriber();
  HopSubscriber(const HopSubscriber&) = delete;
  HopSubscriber& operator=(const HopSubscriber&) = delete;
  HopSubscriber(HopSubscriber&&) = delete;
  HopSubscriber& operator=(HopSubscriber&&) = delete;

  void start();
  void stop() noexcept;
  /// Samples are recorded only while recording (between slices the publisher is paused).
  void set_recording(bool on) noexcept { recording_.store(on, std::memory_order_release); }
  [[nodiscard]] bool matched() const noexcept { return reader_.status().matched.load() > 0; }
  /// Valid after stop().
  [[nodiscard]] const UsHistogram& histogram() const noexcept { return hist_; }
  [[nodiscard]] std::uint64_t received() const noexcept { return received_.load(); }
  [[nodiscard]] bool got_fifo() const noexcept { return thread_.got_fifo(); }

 private:
  void cycle(rt::CycleContext& ctx, std::int64_t timeout_ns) noexcept;
  static rt::ThreadConfig event_mode(rt::ThreadConfig c);

  dds::Reader<geometry_msgs::msg::PoseStampedPubSubType> reader_;
  UsHistogram hist_;
  std::atomic<bool> recording_{false};
  std::atomic<std::uint64_t> received_{0};
  dds::SampleWaiter waiter_;
  geometry_msgs::msg::PoseStamped sample_;
  rt::RtThread thread_;  // last: its body uses the members above
};

}  // namespace lfc::bench
