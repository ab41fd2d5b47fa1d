#pragma once
// The benchmark's results, the table printed at the end and the JSON file (--json).
// JSON layout (pretty-printed through lfc::json; every key is always present; a figure that was
// not measured, or is not finite, is null):
//   { "tool", "machine": {cpus, kernel, load, duration_s, slice_ms, rounds, slices_per_round,
//                  can_backend ("socketcan" | "udp_multicast" | "memory" | "none"), can_backend_note},
//     "stages": { "dds_hop": P, "e2e": P, "e2e_stages": {name: P, ...} (stages.hpp's
//                 kStageNames when stage B ran, {} otherwise),
//                 "chain_dds_receive_to_can_write": P (stage B) },
//     "loops": [ {name, priority, interval_us, "wakeup": P, "cyclictest": P, "ratio_p99"} ],
//     "ratios": { "e2e_p99_over_dds_p99", "wakeup_p99_over_cyclictest_p99": {loop: r} },
//     "daemon": { ran, armed (flying: lfcd in MISSION on lfc-sim), landed, note,
//                 cpu_percent_of_one_core, rss_mib, peak_rss_mib, alloc_violations },
//     "bench_rt_alloc_violations",
//     "goals": [ {name, limit, value, pass} ] }
// where P = {count, overflows, p50_us, p99_us, p999_us, max_us, mean_us} (null when not run).
// Goals are information: pass is true/false, or null when the figure was not measured.

#include "us_histogram.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lfc::bench {

struct LoopResult {
  std::string name;
  int priority = 0;
  std::int64_t interval_us = 0;
  bool got_fifo = true;
  Percentiles wakeup;
  Percentiles cyclictest;
};

struct Goal {
  std::string name;
  std::string limit;            // "<= 1.25"
  std::optional<double> value;  // nullopt: not measured in this run
  std::optional<bool> pass;
};

struct Results {
  int cpus = 0;
  std::string kernel;
  bool load = false;
  double duration_s = 0.0;
  std::int64_t slice_ms = 0;
  int rounds = 0;
  int slices_per_round = 3;  // A, [B,] C1 (lfc loops), C2 (cyclictest)
  std::string can_backend = "none";  // "socketcan" | "udp_multicast" | "memory" | "none" (stage B not run)
  std::string can_backend_note;      // what carried the CAN stage, or why none did
  std::string dds_security = "DDS unauthenticated";  // or "DDS Security: enclave DIR (subject)"
  Percentiles dds_hop;
  std::uint64_t dds_received = 0;
  std::optional<Percentiles> e2e;
  std::vector<std::pair<std::string, Percentiles>> e2e_stages;
  std::optional<Percentiles> chain;  // DDS receive -> CAN write inside lfcd (stage B)
  std::vector<LoopResult> loops;
  bool daemon_ran = false;
  bool daemon_armed = false;   // stage B flew: lfcd armed, in MISSION
  bool daemon_landed = false;  // ... and landed and disarmed at the end
  std::string daemon_note;
  std::optional<double> daemon_cpu_percent;
  std::optional<double> daemon_rss_mib;
  std::optional<double> daemon_peak_rss_mib;
  std::optional<std::uint64_t> daemon_alloc_violations;
  std::uint64_t bench_rt_alloc_violations = 0;
  std::vector<Goal> goals;  // filled by evaluate_goals()
};

/// wakeup_p99 / cyclictest_p99 (nullopt when cyclictest's p99 is 0 or a side has no sample).
std::optional<double> loop_ratio(const LoopResult& l);
/// e2e_p99 / dds_p99, nullopt when either is missing.
std::optional<double> e2e_ratio(const Results& r);
/// Fills r.goals from the figures (issue 16's goals: e2e p99 / DDS p99 <= 1.10 quiet, <= 1.25
/// with --load; wake-up p99 <= 1.1 x cyclictest's; lfcd <= 3 % of a core, VmRSS <= 40 MiB, no RT
/// allocation; chain p50 <= 30 us, p99 <= 100 us).
void evaluate_goals(Results& r);
/// The human-readable table.
std::string format_table(const Results& r);
/// The JSON document described above.
std::string format_json(const Results& r);

}  // namespace lfc::bench
