#include "run_stats.hpp"

#include <spdlog/spdlog.h>

#include <fstream>

namespace lfc::lfcd {

using json::Json;
using json::number;

ThreadRunStats ThreadRunStats::of(const rt::ThreadMonitor& monitor) {
  const rt::ThreadStats s = monitor.snapshot();
  ThreadRunStats t;
  t.name = monitor.config().name;
  t.period_us = monitor.config().period_ns / 1000;
  t.deadline_us = monitor.config().deadline_ns / 1000;
  t.cycles = s.cycles;
  t.deadline_misses = s.missed_deadlines;
  t.overruns = s.overruns;
  t.wake_latency_p99_us = s.wake_latency.p99_ns / 1000;
  t.wake_latency_max_us = s.wake_latency.max_ns / 1000;
  t.exec_time_p99_us = s.exec_time.p99_ns / 1000;
  t.exec_time_max_us = s.exec_time.max_ns / 1000;
  return t;
}

Json to_json(const RunStats& r) {
  Json doc = Json::object();
  Json threads = Json::array();
  std::uint64_t misses = 0;
  for (const ThreadRunStats& t : r.threads) {
    misses += t.deadline_misses;
    Json thread = {{"name", t.name},
                   {"period_us", t.period_us},
                   {"deadline_us", t.deadline_us},
                   {"cycles", t.cycles},
                   {"deadline_misses", t.deadline_misses},
                   {"overruns", t.overruns},
                   {"wake_latency_p99_us", t.wake_latency_p99_us},
                   {"wake_latency_max_us", t.wake_latency_max_us},
                   {"exec_time_p99_us", t.exec_time_p99_us},
                   {"exec_time_max_us", t.exec_time_max_us}};
    threads.push_back(std::move(thread));
  }
  doc["threads"] = std::move(threads);
  doc["deadline_misses"] = misses;
  const rt::HistogramSummary& lat = r.mocap_to_can_latency;
  doc["mocap_to_can_latency_us"] = {{"p50", number(static_cast<double>(lat.p50_ns) / 1e3)},
                                    {"p99", number(static_cast<double>(lat.p99_ns) / 1e3)},
                                    {"max", number(static_cast<double>(lat.max_ns) / 1e3)},
                                    {"mean", number(static_cast<double>(lat.mean_ns) / 1e3)},
                                    {"count", lat.count}};
  const MissionMetrics& m = r.mission;
  doc["mission"] = {{"flown", m.flown},
                    {"duration_s", number(m.duration_s)},
                    {"max_deviation_m", number(m.max_deviation_m)},
                    {"rms_tracking_error_m", number(m.rms_tracking_error_m)},
                    {"final_error_m", number(m.final_error_m)},
                    {"min_clearance_m", number(m.flown ? m.min_clearance_m : -1.0)},
                    {"barrier_steps", m.barrier_steps},
                    {"overrun_steps", m.overrun_steps}};
  doc["final_state"] = flight::to_string(r.final_state);
  doc["alloc_guard"] = {{"installed", r.alloc_guard_installed}, {"violations", r.alloc_violations}};
  doc["mocap"] = {{"received", r.mocap.received},
                  {"accepted", r.mocap.accepted},
                  {"rejected_nan", r.mocap.rejected_nan},
                  {"rejected_jump", r.mocap.rejected_jump},
                  {"rejected_stale", r.mocap.rejected_stale},
                  {"rejected_out_of_order", r.mocap.rejected_out_of_order},
                  {"rejected_future", r.mocap.rejected_future}};
  doc["can"] = {{"rx_malformed", r.can.rx_malformed},
                {"rx_foreign", r.can.rx_foreign},
                {"rx_incomplete", r.can.rx_incomplete},
                {"link_events", r.can.link_events},
                {"mocap_attitude_cycles", r.can.mocap_attitude_cycles}};
  doc["ahrs_late_events"] = r.ahrs_late_events;
  doc["deadline_bursts"] = r.deadline_bursts;
  doc["commands_sent"] = r.commands_sent;
  doc["stop_commands_sent"] = r.stop_commands_sent;
  doc["run_s"] = number(r.run_s);
  Json bodies = Json::array();
  for (const ObstacleBodyRunStats& b : r.obstacles.bodies) {
    Json body = {{"id", b.id},
                 {"topic", b.topic},
                 {"received", b.samples.received},
                 {"accepted", b.samples.accepted},
                 {"rejected_nan", b.samples.rejected_nan},
                 {"rejected_jump", b.samples.rejected_jump},
                 {"rejected_stale", b.samples.rejected_stale},
                 {"rejected_out_of_order", b.samples.rejected_out_of_order},
                 {"rejected_future", b.samples.rejected_future},
                 {"appeared", b.appeared},
                 {"dropped", b.dropped}};
    bodies.push_back(std::move(body));
  }
  doc["obstacles"] = {{"source", r.obstacles.source},
                      {"arrays_accepted", r.obstacles.arrays_accepted},
                      {"arrays_rejected", r.obstacles.arrays_rejected},
                      {"bodies", std::move(bodies)}};
  doc["published"] = r.published;
  doc["onboard_log"] = r.onboard_log;
  if (!r.fleet.is_null()) doc["fleet"] = r.fleet;
  return doc;
}

bool write_run_stats(const std::string& path, const RunStats& stats) {
  std::ofstream out(path);
  if (out) out << json::dump(to_json(stats), 2);
  if (!out) {
    spdlog::error("stats_file: cannot write '{}'", path);
    return false;
  }
  return true;
}

}  // namespace lfc::lfcd
