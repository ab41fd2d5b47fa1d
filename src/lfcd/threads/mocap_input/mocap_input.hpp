#pragma once
// lfcd's first RT thread: mocap in. Blocks on the DDS WaitSet of the mocap reader
// (lfc::dds::MocapReader: validation, stamp mapping, velocity filter, latency compensation) and
// publishes each accepted sample into the MocapState buffer, whose Event wakes the reference
// generator: the head of the event-driven chain.
//
// Not an lfc::rt::RtThread because its wake-up is a Fast DDS WaitSet, not an rt::Event; it
// applies the same ThreadConfig (SCHED_FIFO priority, CPUs, name) and reports every cycle to
// its own rt::ThreadMonitor (planned = the sample's arrival, so the deadline bounds the work
// from DDS wake-up to the hand-over). The loop runs inside an alloc_guard::RtSectionGuard.
//
// Threading: start()/stop() from the composition root; the loop on its own thread; monitor()
// from any thread. stop() wakes the WaitSet and joins.

#include "lfc/dds/mocap_reader.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"

#include <atomic>
#include <thread>

namespace lfc::lfcd {

class MocapInputThread {
 public:
  MocapInputThread(const rt::ThreadConfig& config, dds::MocapReader& reader, rt::LatestValue<MocapState>& out);
  ~MocapInputThread();
  MocapInputThread(const MocapInputThread&) = delete;
  MocapInputThread& operator=(const MocapInputThread&) = delete;

  void start();
  void stop() noexcept;
  [[nodiscard]] rt::ThreadMonitor& monitor() noexcept { return monitor_; }
  [[nodiscard]] const rt::ThreadConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool got_fifo() const noexcept { return got_fifo_.load(); }

 private:
  void loop() noexcept;

  rt::ThreadConfig config_;
  dds::MocapReader& reader_;
  rt::LatestValue<MocapState>& out_;
  rt::ThreadMonitor monitor_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> got_fifo_{false};
  std::thread thread_;
};

}  // namespace lfc::lfcd
