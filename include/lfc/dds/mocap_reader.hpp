#pragma once
// The mocap input: a WaitSet-based reader of geometry_msgs/msg/PoseStamped (one rigid body,
// topic from dds.mocap.topic, QoS profile lfc_stream_reader) feeding a mocap::MocapProcessor. This is
// the first RT thread's work; the daemon runs it in its own thread:
//
//   lfc::dds::MocapReader reader(participant, cfg.topics.mocap_pose, cfg.mocap);
//   lfc::dds::MocapState s;
//   while (running) {
//     const auto r = reader.wait_and_take(20'000'000, s);   // 20 ms
//     if (r.status == lfc::dds::MocapReader::Status::Sample) latest.write(s);
//   }
//   // from another thread, at shutdown: reader.wake();
//
// Memory: the PoseStamped sample, the SampleInfo and the WaitSet's condition list are allocated
// in the constructor; wait_and_take() allocates nothing itself. Fast DDS's own take path is
// measured by tests/dds/test_mocap_reader.cpp (no allocation per sample with frame ids up to 15
// characters; see docs/dds.md "Memory on the take path").
//
// Threading: wait_and_take() from one thread only; wake() and counters() from any thread.
// Not copyable or movable.

#include "lfc/dds/entities.hpp"
#include "lfc/mocap/filter.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

#include "lfc/dds/sample_waiter.hpp"

#include <cstdint>
#include <string>

namespace lfc::dds {

class MocapReader {
 public:
  enum class Status : std::uint8_t {
    Sample,    // `out` holds a new accepted sample
    Timeout,   // nothing arrived within the timeout
    Rejected,  // samples arrived but none was accepted (verdict says why, counters count)
    Woken,     // wake() was called
    Error,     // the WaitSet failed (logged by Fast DDS); treat as Timeout
  };
  struct Result {
    Status status = Status::Timeout;
    mocap::MocapVerdict verdict = mocap::MocapVerdict::Accepted;  // of the last sample taken
    int taken = 0;                                  // samples taken in this call
  };

  /// Creates the reader; throws DdsError (topic/type clash, missing profile) or
  /// std::invalid_argument (bad mocap::MocapConfig).
  MocapReader(Participant& p, const std::string& topic, const mocap::MocapConfig& cfg);
  ~MocapReader();
  MocapReader(const MocapReader&) = delete;
  MocapReader& operator=(const MocapReader&) = delete;
  MocapReader(MocapReader&&) = delete;
  MocapReader& operator=(MocapReader&&) = delete;

  /// Waits up to timeout_ns for data, takes every queued sample (keep-last-1 makes that one in
  /// steady state), runs each through the processor and leaves the newest accepted in `out`.
  /// RT-safe apart from the Fast DDS internals noted above (a brief internal mutex per take).
  Result wait_and_take(std::int64_t timeout_ns, MocapState& out) noexcept;
  /// Makes a blocked wait_and_take() return Woken (shutdown). Any thread.
  void wake() noexcept;

  [[nodiscard]] const mocap::MocapProcessor& processor() const noexcept { return processor_; }
  [[nodiscard]] mocap::MocapProcessor& processor() noexcept { return processor_; }
  [[nodiscard]] const MatchStatus& match_status() const noexcept { return reader_.status(); }
  [[nodiscard]] const std::string& topic() const noexcept { return reader_.topic_name(); }

 private:
  Reader<geometry_msgs::msg::PoseStampedPubSubType> reader_;
  mocap::MocapProcessor processor_;
  SampleWaiter waiter_;
  geometry_msgs::msg::PoseStamped sample_;
  fdds::SampleInfo info_;
};

}  // namespace lfc::dds
