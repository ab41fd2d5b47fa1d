#pragma once
// How the reference generator judges the CAN interface's last BusHealth report, and the two
// rules (ahrs_fresh, fc_usable) that the CAN thread applies with the same functions (pure logic).
//
// The report is computed at the CAN cycle's start (BusHealth::stamp_ns) and read later by the
// reference generator on its own cycle, so its age is the CAN thread's cycle time plus however
// long the thread was preempted or slept. The rules, all on CLOCK_MONOTONIC:
//  - the attitude controller counts as online only while the last ahrs.Solution is younger than
//    the configured ahrs timeout, measured at the reader's now (not the reporter's);
//  - the flight controller's node counts as online while its NodeStatus is within
//    node_offline_ms and reports a health below critical (the CAN thread's judgement);
//  - the last ahrs.Solution's age at the reader's now is reported as it is (the graded
//    attitude-link failsafes judge it), whether or not the report is fresh;
//  - a report older than the stale limit vouches for nothing (ESCs, attitude, node): the limit is
//    kBusReportStale_ns (500 ms) or the ahrs timeout when that is longer. A fixed 500 ms limit
//    below a longer configured ahrs timeout declared a controller offline whose data was
//    within its own timeout, whenever one CAN cycle (preempted on a one-CPU machine) took
//    more than 500 ms.
// Threading: pure functions, no state. RT-safe.

#include "lfc/can/dronecan/messages.hpp"
#include "lfc/lfcd/shared_state.hpp"

#include <algorithm>
#include <cstdint>

namespace lfc::lfcd {

inline constexpr std::int64_t kBusReportStale_ns = 500'000'000;

/// The one ahrs rule, wherever it is judged (the CAN thread at its cycle, the reference
/// generator at its own): the last ahrs.Solution, received at stamp_ns (0: none yet), is fresh at
/// now_ns while it is no older than timeout_ms. RT-safe.
[[nodiscard]] inline bool ahrs_fresh(std::int64_t stamp_ns, std::int64_t now_ns, double timeout_ms) noexcept {
  return stamp_ns > 0 && now_ns - stamp_ns <= static_cast<std::int64_t>(timeout_ms * 1e6);
}

/// The one flight-controller rule: its node may be relied on while its NodeStatus is within
/// node_offline_ms (node_online) and its health is below critical. RT-safe.
[[nodiscard]] inline bool fc_usable(bool node_online, std::uint8_t health) noexcept {
  return node_online && health < dronecan::NodeStatus::kHealthCritical;
}

/// What the state machine may believe about the bus at now_ns.
struct BusView {
  bool attitude_online = false;
  bool fc_node_online = false;
  bool escs_online = false;
  bool escs_healthy = false;
  std::int64_t ahrs_age_ns = -1;  ///< now - the last ahrs.Solution (never negative); -1: none yet
};

/// Judges report `b` at now_ns with the configured ahrs timeout (ms). RT-safe.
[[nodiscard]] inline BusView judge_bus(const BusHealth& b, std::int64_t now_ns, double ahrs_timeout_ms) noexcept {
  const auto ahrs_timeout_ns = static_cast<std::int64_t>(ahrs_timeout_ms * 1e6);
  const std::int64_t stale_ns = std::max(kBusReportStale_ns, ahrs_timeout_ns);
  BusView v;
  // The age is a fact about the last solution, whatever the report's own age.
  if (b.ahrs_stamp_ns > 0) v.ahrs_age_ns = std::max<std::int64_t>(0, now_ns - b.ahrs_stamp_ns);
  const bool report_fresh = b.stamp_ns > 0 && now_ns - b.stamp_ns < stale_ns;
  if (!report_fresh) return v;
  v.attitude_online = b.attitude_online && ahrs_fresh(b.ahrs_stamp_ns, now_ns, ahrs_timeout_ms);
  v.fc_node_online = fc_usable(b.fc_node_online, b.fc_health);
  v.escs_online = b.escs_online;
  v.escs_healthy = b.escs_healthy;
  return v;
}

}  // namespace lfc::lfcd
