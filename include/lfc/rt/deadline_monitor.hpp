#pragma once
// lfc::rt::ThreadMonitor: the deadline monitor of one real-time thread.
//
// The RT thread reports each cycle (record(), after the cycle body) with four timestamps; the
// monitor keeps, in lock-free counters and allocation-free histograms:
//   wake-up latency   woke - planned (periodic: the release time; event mode: the signal time)
//   execution time    end - woke
//   overruns          cycles with end - planned > period (the next release was already due)
//   missed deadlines  cycles with end - planned > deadline
//   input age         woke - stamp of the newest input the cycle used (when the body reports one)
// and a fault policy that raises and clears named faults:
//   kDeadlineMiss  raised on the miss_fault_after-th consecutive missed deadline, cleared after
//                  miss_clear_after consecutive cycles on time
//   kInputStale    raised on a cycle whose input is older than input_max_age_ns (or that reported
//                  no input while a limit is set), cleared on the first cycle with fresh input
//   kStalled       raised by check() (a supervisor thread) when no cycle ended for stall_after_ns,
//                  cleared by the next cycle that ends
// faults() is a bitmask of Fault values, readable lock-free by the daemon's failsafe logic.
//
// Threading: record() from the monitored thread only (single writer); check() from one
// supervisor thread; snapshot(), faults() and the accessors from any thread. Nothing here locks,
// allocates or throws after construction; a reader never disturbs the writer beyond cache reads.
// Time comes from the caller (record) or from the injected Clock (check), so tests use FakeClock.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <string>

#include "lfc/rt/clock.hpp"
#include "lfc/rt/histogram.hpp"

namespace lfc::rt {

enum class Fault : std::uint32_t {
  kDeadlineMiss = 1U << 0,
  kInputStale = 1U << 1,
  kStalled = 1U << 2,
};
inline constexpr std::size_t kFaultKinds = 3;
/// "deadline_miss", "input_stale", "stalled". RT-safe (static strings).
const char* fault_name(Fault f) noexcept;
/// The fault of bit index i (0..kFaultKinds-1).
Fault fault_at(std::size_t i) noexcept;
/// Comma-separated names of the faults set in `mask` ("" when none). Not RT-safe (allocates).
std::string fault_names(std::uint32_t mask);

/// Sentinel for "this cycle used no timestamped input".
inline constexpr std::int64_t kNoInput = std::numeric_limits<std::int64_t>::min();

struct MonitorConfig {
  std::string name;                  // thread name, for telemetry
  std::int64_t period_ns = 0;        // > 0: release period (periodic) or expected input period (event)
  std::int64_t deadline_ns = 0;      // (0, period]; 0 means "= period"
  std::uint32_t miss_fault_after = 3;   // >= 1 consecutive misses raise kDeadlineMiss
  std::uint32_t miss_clear_after = 10;  // >= 1 consecutive on-time cycles clear it
  std::int64_t input_max_age_ns = 0;    // 0: no input-age check
  std::int64_t stall_after_ns = 0;      // 0: 5 periods (plus the event timeout in event mode)

  /// Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

/// One cycle as the runner saw it (all CLOCK_MONOTONIC ns).
struct CycleSample {
  std::int64_t planned_ns = 0;  // release time (periodic) or signal time (event)
  std::int64_t woke_ns = 0;     // when the thread started the cycle
  std::int64_t end_ns = 0;      // when the cycle body returned
  std::int64_t input_stamp_ns = kNoInput;  // stamp of the newest input used, or kNoInput
  std::uint64_t skipped_periods = 0;       // releases skipped after an overrun (periodic)
  bool event_timeout = false;              // event mode: woke by timeout, not by a signal
};

/// A copy of the statistics for telemetry and logs.
struct ThreadStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_periods = 0;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t event_timeouts = 0;
  std::uint64_t stale_inputs = 0;
  std::uint32_t consecutive_misses = 0;
  std::uint32_t faults = 0;  // Fault bitmask
  std::array<std::uint64_t, kFaultKinds> fault_raises{};  // times each fault was raised
  std::int64_t last_end_ns = 0;
  HistogramSummary wake_latency;
  HistogramSummary exec_time;
  HistogramSummary input_age;
};

class ThreadMonitor {
 public:
  /// Validates `config` (throws std::invalid_argument). `clock` must outlive the monitor.
  /// Not RT-safe (start-up).
  explicit ThreadMonitor(MonitorConfig config, const Clock& clock = MonoClock::instance());
  ThreadMonitor(const ThreadMonitor&) = delete;
  ThreadMonitor& operator=(const ThreadMonitor&) = delete;
  ThreadMonitor(ThreadMonitor&&) = delete;
  ThreadMonitor& operator=(ThreadMonitor&&) = delete;
  ~ThreadMonitor() = default;

  /// Monitored thread only: account one finished cycle and apply the fault policy.
  /// RT-safe: wait-free, no allocation.
  void record(const CycleSample& sample) noexcept;

  /// Supervisor thread: raise kStalled when no cycle ended within stall_after_ns of the clock's
  /// now (or of the monitor's creation before the first cycle). Returns faults(). RT-safe.
  std::uint32_t check() noexcept;

  /// Current Fault bitmask. Any thread; RT-safe (one atomic load).
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_.load(std::memory_order_acquire); }
  [[nodiscard]] bool has(Fault f) const noexcept { return (faults() & static_cast<std::uint32_t>(f)) != 0; }
  /// All statistics. Any thread; RT-safe but meant for telemetry (copies ~15 KiB of buckets
  /// through the stack).
  [[nodiscard]] ThreadStats snapshot() const noexcept;
  [[nodiscard]] const MonitorConfig& config() const noexcept { return config_; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_acquire); }

  /// A one-line human summary (not RT-safe: allocates), e.g. for a periodic stats log:
  /// "pos: cycles=1000 overruns=0 missed=0 faults=- wake p50/p99/p99.9/max=12/40/80/95 us ..."
  [[nodiscard]] std::string format() const;

 private:
  void raise(Fault f) noexcept;
  void clear(Fault f) noexcept;
  static void bump(std::atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  MonitorConfig config_;
  const Clock& clock_;
  std::int64_t created_ns_;
  // Writer-side counters (single writer: plain load+store, no RMW).
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> skipped_{0};
  std::atomic<std::uint64_t> missed_{0};
  std::atomic<std::uint64_t> timeouts_{0};
  std::atomic<std::uint64_t> stale_{0};
  std::atomic<std::uint32_t> consecutive_misses_{0};
  std::uint32_t consecutive_ok_ = 0;  // writer-private
  std::atomic<std::int64_t> last_end_ns_{0};
  // Written by both the RT thread and the supervisor: atomic RMW.
  std::atomic<std::uint32_t> faults_{0};
  std::array<std::atomic<std::uint64_t>, kFaultKinds> raises_{};
  LatencyHistogram wake_latency_;
  LatencyHistogram exec_time_;
  LatencyHistogram input_age_;
};

}  // namespace lfc::rt
