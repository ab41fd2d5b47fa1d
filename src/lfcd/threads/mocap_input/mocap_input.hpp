#pragma once
// lfcd's first RT thread: mocap in. An lfc::rt::RtThread whose body waits for its own input:
// it blocks on the DDS WaitSet of the mocap reader (lfc::dds::MocapReader, over the pure
// mocap::MocapProcessor: validation, stamp mapping, velocity filter, latency compensation) and
// publishes each accepted sample into the MocapState buffer, whose Event wakes the reference
// generator: the head of the event-driven chain.
//
// The thread is set up like every other RT thread (rt::RtThread: SCHED_FIFO priority, CPUs,
// name, stack_kib, prefault_kib, lock_memory, the allocation guard) and reports every cycle to
// its rt::ThreadMonitor: planned = the sample's arrival, so the deadline bounds the work from
// DDS wake-up to the hand-over; a WaitSet timeout is an event timeout.
//
// Threading: start()/stop() from the composition root; the loop on its own thread; monitor()
// from any thread. stop() wakes the WaitSet and joins.

#include "lfc/dds/mocap_reader.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"

namespace lfc::lfcd {

class MocapInputThread {
 public:
  MocapInputThread(const rt::ThreadConfig& config, dds::MocapReader& reader, rt::LatestValue<MocapState>& out);
  MocapInputThread(const MocapInputThread&) = delete;
  MocapInputThread& operator=(const MocapInputThread&) = delete;

  void start() { thread_.start(); }
  void stop() noexcept { thread_.stop(); }
  [[nodiscard]] rt::ThreadMonitor& monitor() noexcept { return thread_.monitor(); }
  [[nodiscard]] const rt::ThreadConfig& config() const noexcept { return thread_.config(); }
  [[nodiscard]] bool got_fifo() const noexcept { return thread_.got_fifo(); }

 private:
  void cycle(rt::CycleContext& ctx, std::int64_t timeout_ns) noexcept;

  dds::MocapReader& reader_;
  rt::LatestValue<MocapState>& out_;
  MocapState sample_{};
  rt::RtThread thread_;  // last: its body uses the members above
};

}  // namespace lfc::lfcd
