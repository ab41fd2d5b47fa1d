#pragma once
// Stage C, wake-up latency of lfc's periodic RT loop: an lfc::rt::RtThread in periodic mode at a
// daemon thread's SCHED_FIFO priority and the loop's interval, whose body only records
// (woke_ns - planned_ns), i.e. how late clock_nanosleep(TIMER_ABSTIME) returned: the quantity
// cyclictest measures. Compared with cyclictest at the same priority and interval
// (cyclictest.hpp), in alternating slices.
//
// Threading: run_slice() from the orchestrator thread; the histograms are written by the RT
// threads and read after run_slice() returned (the threads are joined).

#include "us_histogram.hpp"

#include "lfc/rt/thread.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lfc::bench {

struct LoopProbe {
  std::string name;            // the daemon thread it stands for: mocap_input, ...
  rt::ThreadConfig thread;     // periodic, at the daemon thread's priority and CPU set
  std::int64_t interval_us = 0;
  UsHistogram rt_hist;         // lfc RtThread wake-up latency
  UsHistogram cyclictest_hist; // cyclictest at the same priority and interval
  bool got_fifo = true;        // every slice's RtThread got SCHED_FIFO
  std::uint64_t overruns = 0;

  /// `daemon_thread`: the lfcd thread's config; its name, priority and CPUs are kept, it runs
  /// periodic every interval_us. Throws std::invalid_argument (ThreadConfig::validate).
  LoopProbe(std::string loop_name, const rt::ThreadConfig& daemon_thread, std::int64_t interval, std::int64_t limit_us);
};

/// Runs one RtThread per probe, all at once, for slice_ns; adds their wake-up latencies (the
/// first cycle of each slice, which has no earlier release, is not counted). Not RT-safe itself.
void run_rt_slice(std::vector<std::unique_ptr<LoopProbe>>& probes, std::int64_t slice_ns);

}  // namespace lfc::bench
