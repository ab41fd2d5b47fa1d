#include "lfc/rt/deadline_monitor.hpp"

#include <bit>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lfc::rt {

namespace {

constexpr std::array<const char*, kFaultKinds> kFaultNames = {"deadline_miss", "input_stale", "stalled"};

[[noreturn]] void bad_field(const MonitorConfig& c, const std::string& field, std::int64_t value,
                            const std::string& allowed) {
  throw std::invalid_argument("deadline monitor '" + c.name + "': " + field + " = " + std::to_string(value) +
                              " is invalid (" + allowed + ")");
}

std::size_t bit_index(Fault f) noexcept {
  return static_cast<std::size_t>(std::countr_zero(static_cast<std::uint32_t>(f)));
}

}  // namespace

const char* fault_name(Fault f) noexcept {
  const std::size_t i = bit_index(f);
  return i < kFaultKinds ? kFaultNames[i] : "unknown";
}

Fault fault_at(std::size_t i) noexcept { return static_cast<Fault>(1U << i); }

std::string fault_names(std::uint32_t mask) {
  std::string out;
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    if ((mask & (1U << i)) == 0) continue;
    if (!out.empty()) out += ",";
    out += kFaultNames[i];
  }
  return out;
}

void MonitorConfig::validate() const {
  if (period_ns <= 0) bad_field(*this, "period_ns", period_ns, "must be > 0");
  if (deadline_ns < 0 || deadline_ns > period_ns)
    bad_field(*this, "deadline_ns", deadline_ns, "must be in (0, period_ns], or 0 for = period");
  if (miss_fault_after < 1) bad_field(*this, "miss_fault_after", miss_fault_after, "must be >= 1");
  if (miss_clear_after < 1) bad_field(*this, "miss_clear_after", miss_clear_after, "must be >= 1");
  if (input_max_age_ns < 0) bad_field(*this, "input_max_age_ns", input_max_age_ns, "must be >= 0");
  if (stall_after_ns < 0) bad_field(*this, "stall_after_ns", stall_after_ns, "must be >= 0");
}

ThreadMonitor::ThreadMonitor(MonitorConfig config, const Clock& clock)
    : config_(std::move(config)), clock_(clock), created_ns_(clock.now_ns()) {
  config_.validate();
  if (config_.deadline_ns == 0) config_.deadline_ns = config_.period_ns;
  if (config_.stall_after_ns == 0) config_.stall_after_ns = 5 * config_.period_ns;
}

void ThreadMonitor::raise(Fault f) noexcept {
  const auto bit = static_cast<std::uint32_t>(f);
  const std::uint32_t before = faults_.fetch_or(bit, std::memory_order_acq_rel);
  if ((before & bit) == 0) raises_[bit_index(f)].fetch_add(1, std::memory_order_relaxed);
}

void ThreadMonitor::clear(Fault f) noexcept {
  faults_.fetch_and(~static_cast<std::uint32_t>(f), std::memory_order_acq_rel);
}

void ThreadMonitor::record(const CycleSample& s) noexcept {
  const std::int64_t response_ns = s.end_ns - s.planned_ns;
  wake_latency_.record(s.woke_ns - s.planned_ns);
  exec_time_.record(s.end_ns - s.woke_ns);
  if (response_ns > config_.period_ns) bump(overruns_);
  if (s.skipped_periods > 0) {
    skipped_.store(skipped_.load(std::memory_order_relaxed) + s.skipped_periods, std::memory_order_relaxed);
  }
  if (s.event_timeout) bump(timeouts_);

  if (response_ns > config_.deadline_ns) {
    bump(missed_);
    consecutive_ok_ = 0;
    const std::uint32_t misses = consecutive_misses_.load(std::memory_order_relaxed) + 1;
    consecutive_misses_.store(misses, std::memory_order_relaxed);
    if (misses >= config_.miss_fault_after) raise(Fault::kDeadlineMiss);
  } else {
    consecutive_misses_.store(0, std::memory_order_relaxed);
    if (consecutive_ok_ < config_.miss_clear_after) ++consecutive_ok_;
    if (consecutive_ok_ >= config_.miss_clear_after && (faults() & static_cast<std::uint32_t>(Fault::kDeadlineMiss)) != 0)
      clear(Fault::kDeadlineMiss);
  }

  if (s.input_stamp_ns != kNoInput) input_age_.record(s.woke_ns - s.input_stamp_ns);
  if (config_.input_max_age_ns > 0) {
    const bool stale = s.input_stamp_ns == kNoInput || s.woke_ns - s.input_stamp_ns > config_.input_max_age_ns;
    if (stale) {
      bump(stale_);
      raise(Fault::kInputStale);
    } else if ((faults() & static_cast<std::uint32_t>(Fault::kInputStale)) != 0) {
      clear(Fault::kInputStale);
    }
  }

  last_end_ns_.store(s.end_ns, std::memory_order_release);
  if ((faults() & static_cast<std::uint32_t>(Fault::kStalled)) != 0) clear(Fault::kStalled);
  cycles_.store(cycles_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

std::uint32_t ThreadMonitor::check() noexcept {
  const std::int64_t now = clock_.now_ns();
  const std::int64_t last = cycles() == 0 ? created_ns_ : last_end_ns_.load(std::memory_order_acquire);
  if (now - last > config_.stall_after_ns) raise(Fault::kStalled);
  return faults();
}

ThreadStats ThreadMonitor::snapshot() const noexcept {
  ThreadStats st;
  st.cycles = cycles();
  st.overruns = overruns_.load(std::memory_order_relaxed);
  st.skipped_periods = skipped_.load(std::memory_order_relaxed);
  st.missed_deadlines = missed_.load(std::memory_order_relaxed);
  st.event_timeouts = timeouts_.load(std::memory_order_relaxed);
  st.stale_inputs = stale_.load(std::memory_order_relaxed);
  st.consecutive_misses = consecutive_misses_.load(std::memory_order_relaxed);
  st.faults = faults();
  for (std::size_t i = 0; i < kFaultKinds; ++i) st.fault_raises[i] = raises_[i].load(std::memory_order_relaxed);
  st.last_end_ns = last_end_ns_.load(std::memory_order_acquire);
  st.wake_latency = wake_latency_.summary();
  st.exec_time = exec_time_.summary();
  st.input_age = input_age_.summary();
  return st;
}

std::string ThreadMonitor::format() const {
  const ThreadStats st = snapshot();
  const auto us = [](const HistogramSummary& h) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.1f/%.1f/%.1f/%.1f us", static_cast<double>(h.p50_ns) / 1e3,
                  static_cast<double>(h.p99_ns) / 1e3, static_cast<double>(h.p999_ns) / 1e3,
                  static_cast<double>(h.max_ns) / 1e3);
    return std::string(buf);
  };
  const std::string faults = fault_names(st.faults);
  std::string out = config_.name + ": cycles=" + std::to_string(st.cycles) + " overruns=" +
                    std::to_string(st.overruns) + " missed=" + std::to_string(st.missed_deadlines) +
                    " timeouts=" + std::to_string(st.event_timeouts) + " stale=" + std::to_string(st.stale_inputs) +
                    " faults=" + (faults.empty() ? "-" : faults) + " wake p50/p99/p99.9/max=" + us(st.wake_latency) +
                    " exec=" + us(st.exec_time);
  if (st.input_age.count > 0) out += " input_age=" + us(st.input_age);
  return out;
}

}  // namespace lfc::rt
