#pragma once
// lfc::lfcd::RunStats: what lfcd says about a run once it has stopped, written to `stats_file`
// (the SIL flights, the demo and repeat-flights read it with jq). Pretty-printed JSON, keys in
// this order:
//   threads [{name, period_us, deadline_us, cycles, deadline_misses, overruns,
//             wake_latency_p99_us, wake_latency_max_us, exec_time_p99_us, exec_time_max_us}],
//   deadline_misses, mocap_to_can_latency_us {p50, p99, max, mean, count},
//   mission {flown, duration_s, max_deviation_m, rms_tracking_error_m, final_error_m,
//            min_clearance_m (-1 when no mission was flown), barrier_steps, overrun_steps},
//   final_state, alloc_guard {installed, violations},
//   mocap {received, accepted, rejected_nan, rejected_jump, rejected_stale,
//          rejected_out_of_order, rejected_future},
//   can {rx_malformed, rx_foreign, rx_incomplete, link_events, mocap_attitude_cycles},
//   ahrs_late_events, deadline_bursts,
//   commands_sent, stop_commands_sent, run_s,
//   obstacles {source, arrays_accepted, arrays_rejected,
//              bodies [{id, topic, received, accepted, rejected_nan, rejected_jump,
//                       rejected_stale, rejected_out_of_order, rejected_future, appeared, dropped}]},
//   published {DDS topic: samples its writer published},
//   onboard_log {enabled, folder, files, failures, lanes {mocap|telemetry|command:
//                {dropped_queue_full}}, topics {DDS topic: {ros_topic, direction, handed_over,
//                too_large, logged, outside_flight}}} (logger/flight_logger.hpp)
// Times in us are whole microseconds (truncated), except the latency's (fractional). A
// non-finite figure is null.
//
// Not real-time code (allocates): built and written once, after the threads are joined.

#include "lfc/common/json.hpp"
#include "lfc/flight/state_machine.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/histogram.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lfc::lfcd {

struct ThreadRunStats {
  std::string name;
  std::int64_t period_us = 0;
  std::int64_t deadline_us = 0;
  std::uint64_t cycles = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t overruns = 0;
  std::int64_t wake_latency_p99_us = 0;
  std::int64_t wake_latency_max_us = 0;
  std::int64_t exec_time_p99_us = 0;
  std::int64_t exec_time_max_us = 0;

  /// The figures of one thread's monitor.
  static ThreadRunStats of(const rt::ThreadMonitor& monitor);
};

/// What the mocap input refused (mocap::MocapCounters at the end of the run).
struct MocapRunStats {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected_nan = 0;
  std::uint64_t rejected_jump = 0;
  std::uint64_t rejected_stale = 0;
  std::uint64_t rejected_out_of_order = 0;
  std::uint64_t rejected_future = 0;
};

/// What the CAN receive path refused.
struct CanRunStats {
  std::uint64_t rx_malformed = 0;
  std::uint64_t rx_foreign = 0;  ///< 11-bit, service and unknown-type frames
  std::uint64_t rx_incomplete = 0;
  std::uint64_t link_events = 0;  ///< the interface went down, came up, vanished or was re-created
  std::uint64_t mocap_attitude_cycles = 0;  ///< motors mode: cycles flown on the mocap orientation
};

/// One obstacle body over the run (its processor's counters and the stale-body rule's events).
struct ObstacleBodyRunStats {
  std::uint32_t id = 0;
  std::string topic;
  MocapRunStats samples;  ///< received, accepted and each rejection, as for the vehicle
  std::uint64_t appeared = 0;
  std::uint64_t dropped = 0;
};

/// What the obstacle input took (dds.obstacles).
struct ObstacleRunStats {
  std::string source = "both";  ///< dds.obstacles.source
  std::uint64_t arrays_accepted = 0;
  std::uint64_t arrays_rejected = 0;
  std::vector<ObstacleBodyRunStats> bodies;  ///< the bodies read, in configuration order
};

struct RunStats {
  std::vector<ThreadRunStats> threads;
  rt::HistogramSummary mocap_to_can_latency;
  MissionMetrics mission;
  flight::State final_state = flight::State::kDisarmed;
  bool alloc_guard_installed = false;
  std::uint64_t alloc_violations = 0;
  MocapRunStats mocap;
  CanRunStats can;
  std::uint32_t ahrs_late_events = 0;
  std::uint32_t deadline_bursts = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t stop_commands_sent = 0;
  double run_s = 0.0;
  ObstacleRunStats obstacles;
  /// Samples each of the daemon's writers published (by DDS topic), and the onboard log's own
  /// account (FlightLogger::summary()).
  std::map<std::string, std::uint64_t> published;
  json::Json onboard_log;
  /// A fleet vehicle's: name, per member the odometry counters, fleet commands, the mission's
  /// neighbour figures (null without a fleet: the key is left out).
  json::Json fleet;
};

/// The document described above (deadline_misses is the threads' sum).
json::Json to_json(const RunStats& stats);
/// Writes it to `path`; false (and an error on the log) when the file cannot be written.
bool write_run_stats(const std::string& path, const RunStats& stats);

}  // namespace lfc::lfcd
