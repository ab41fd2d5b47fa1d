#pragma once
// cyclictest (rt-tests) as the machine's reference: one cyclictest process per measured loop,
// one thread at the loop's SCHED_FIFO priority and interval, histogram in 1 us buckets.
//
//   cyclictest -q -m --default-system -t 1 -p PRIO -i INTERVAL_US -l LOOPS -h LIMIT_US --histfile F
//
// --default-system: cyclictest leaves /dev/cpu_dma_latency alone, as lfc's loops do, so both
// run under the same power-management settings. -m: memory locked, as RtThread does.
// Not RT-safe; orchestrator thread only.

#include "us_histogram.hpp"
#include "process.hpp"

#include <memory>
#include <string>

namespace lfc::bench {

struct CyclictestSpec {
  int priority = 0;               // 1..99
  std::int64_t interval_us = 0;
  std::int64_t loops = 0;
  std::int64_t limit_us = 0;      // histogram limit (= the UsHistogram's)
  std::string histfile;           // where cyclictest writes its histogram
};

/// The command line for `spec` (exposed for the report and tests).
std::vector<std::string> cyclictest_argv(const CyclictestSpec& spec);

/// Starts cyclictest for `spec` (stderr silenced). Throws std::runtime_error when it cannot start.
std::unique_ptr<Child> start_cyclictest(const CyclictestSpec& spec);

/// Parses a cyclictest --histfile (bucket lines "US COUNT", "# Max Latencies: N",
/// "# Histogram Overflows: N") into `into`. Throws std::runtime_error naming the file and line
/// when it is missing or malformed, or holds no sample.
void parse_cyclictest_us_histogram(const std::string& path, UsHistogram& into);

}  // namespace lfc::bench
