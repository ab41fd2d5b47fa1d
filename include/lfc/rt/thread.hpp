#pragma once
// lfc::rt::RtThread: runs a cycle body on its own real-time thread, periodically or on events,
// and reports every cycle to a ThreadMonitor.
//
// Lifecycle (not RT-safe, from the composition root): construct with a validated ThreadConfig and
// a body, start() (creates the thread, applies SCHED_FIFO, affinity and name, locks memory once
// per process, pre-faults the stack, then waits until the thread is set up), stop() (joins; also
// done by the destructor). The loop itself is RT-safe: it does not allocate, lock or log; the body
// must not either (wrap checks: the loop runs inside an alloc_guard::RtSectionGuard).
//
// Modes:
//   periodic  releases at start + k * period_ns on clock_nanosleep(CLOCK_MONOTONIC,
//             TIMER_ABSTIME): no drift, whatever the body's duration. A cycle that ends after the
//             next release is an overrun: the releases already in the past are skipped (counted as
//             skipped_periods) and the thread goes back onto the same time grid; it never runs a
//             burst of catch-up cycles.
//   event     waits on an Event (typically the one its upstream LatestValue signals) for at most
//             event_timeout_ns; runs the body on each wake-up; a timeout runs the body too, with
//             CycleContext::event_timeout set, so the body can apply its stale-input fallback.
// Shutdown: stop() sets a flag and, in event mode, signals the Event; the thread leaves its loop
// at the next wake-up, i.e. within one period (periodic) or at once (event).
//
// Missing privileges: when SCHED_FIFO is refused (EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO below
// the priority), mlockall fails (no CAP_IPC_LOCK and RLIMIT_MEMLOCK too small), or the CPU set is
// not available (EINVAL), the thread still starts (SCHED_OTHER / unlocked / any CPU) and ONE
// warning per kind per process names the capability or limit (spdlog default logger, from the
// thread calling start()). rt_privilege_report() tells what was applied.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <pthread.h>
#include <string>
#include <vector>

#include "lfc/common/config.hpp"
#include "lfc/rt/deadline_monitor.hpp"
#include "lfc/rt/event.hpp"

namespace lfc::rt {

enum class RunMode { kPeriodic, kEvent };

/// Everything a thread needs from configuration. Durations in ns here; the YAML keys carry _us.
struct ThreadConfig {
  std::string name;                  // 1..15 characters (the kernel's thread-name limit)
  int priority = 0;                  // 0: SCHED_OTHER; 1..99: SCHED_FIFO priority
  std::vector<int> cpus;             // CPU affinity; empty: any CPU
  RunMode mode = RunMode::kPeriodic;
  std::int64_t period_ns = 10'000'000;  // release period (periodic) / expected input period (event)
  std::int64_t deadline_ns = 0;         // (0, period]; 0: = period
  std::int64_t event_timeout_ns = 0;    // event mode: wake-up timeout; 0: 2 * period
  std::size_t stack_kib = 512;          // thread stack size
  std::size_t prefault_kib = 256;       // stack touched at start-up (< stack_kib - 64)
  bool lock_memory = true;              // mlockall(MCL_CURRENT | MCL_FUTURE) once per process
  // Deadline-monitor policy (see deadline_monitor.hpp).
  std::uint32_t miss_fault_after = 3;
  std::uint32_t miss_clear_after = 10;
  std::int64_t input_max_age_ns = 0;

  /// Reads a thread mapping, e.g.
  ///   name: pos           priority: 80        cpus: [1]
  ///   mode: periodic      period_us: 2000     deadline_us: 1500
  ///   event_timeout_us: 20000   stack_kib: 512   prefault_kib: 256   lock_memory: true
  ///   miss_fault_after: 3  miss_clear_after: 10  input_max_age_us: 30000
  /// Only name and period_us are required. Calls finish() on `s` (unknown keys are errors) and
  /// validate(); throws lfc::config::ConfigError "file:line: key: reason". Not RT-safe.
  static ThreadConfig from_section(const config::Section& s);

  /// The one (key, range) table of the number keys, read by from_section and checked by
  /// validate(); the *_us keys fill the *_ns members.
  static const std::array<config::IntegerKey<ThreadConfig>, 9>& integer_keys();

  /// Throws std::invalid_argument naming the key, value and allowed range. Not RT-safe.
  void validate() const;
  /// The monitor configuration this thread's ThreadMonitor uses.
  [[nodiscard]] MonitorConfig monitor_config() const;
  [[nodiscard]] std::int64_t effective_event_timeout_ns() const noexcept {
    return event_timeout_ns > 0 ? event_timeout_ns : 2 * period_ns;
  }
};

/// What the body sees each cycle. The body may set input_stamp_ns to the CLOCK_MONOTONIC stamp of
/// the newest input it used (the monitor turns it into input age and the kInputStale fault).
struct CycleContext {
  std::uint64_t index = 0;          // 0, 1, 2, ... cycles run so far
  std::int64_t planned_ns = 0;      // release time (periodic) / signal time (event)
  std::int64_t woke_ns = 0;         // when this cycle started
  bool event_timeout = false;       // event mode: no signal within the timeout
  std::int64_t input_stamp_ns = kNoInput;
};

/// The cycle body. Called on the RT thread; must be RT-safe and must not throw (the loop is
/// noexcept: an escaping exception terminates the process). The std::function is built at
/// start-up; calling it does not allocate.
using CycleBody = std::function<void(CycleContext&)>;

/// A body that waits for its own input (a Fast DDS WaitSet: the mocap thread): it blocks for at
/// most the thread's event timeout, then fills planned_ns (when its input arrived, or the
/// timeout's expiry), woke_ns and event_timeout, and does the cycle's work. `unblock` makes a
/// waiting body return soon (stop() calls it). Same rules as CycleBody.
struct WaitingBody {
  std::function<void(CycleContext&, std::int64_t timeout_ns)> cycle;
  std::function<void()> unblock;
};

/// What the process managed to apply, for the start-up banner and tests.
struct RtPrivilegeReport {
  bool fifo_refused = false;     // some thread asked for SCHED_FIFO and got SCHED_OTHER
  bool mlock_failed = false;     // mlockall failed
  bool affinity_failed = false;  // some thread's CPU set was rejected
  bool memory_locked = false;    // mlockall succeeded
  std::vector<std::string> warnings;  // the warnings logged, one per kind
};
/// Thread-safe copy of the process-wide report. Not RT-safe.
RtPrivilegeReport rt_privilege_report();

/// mlockall(MCL_CURRENT | MCL_FUTURE), once per process (later calls return the first result).
/// On failure logs the one warning naming CAP_IPC_LOCK / RLIMIT_MEMLOCK. Not RT-safe.
bool lock_process_memory();

/// The CPU list `key` of `s` (`cpus: [0, 1]`): integers in [0, CPU_SETSIZE); empty when absent.
/// Throws config::ConfigError naming the key. Not RT-safe.
std::vector<int> cpus_from_section(const config::Section& s, const std::string& key);

/// Confines the calling thread, and so every thread it creates afterwards without a CPU set of
/// its own (the DDS library's, the logger's, telemetry, commands), to `cpus`. Returns the CPUs
/// the caller could run on before (to give back to an RT thread of `cpus: []`, which would
/// otherwise inherit the confinement); empty when the set is refused (warned once, naming the
/// set and the reason; nothing changes). Call at start-up, before those threads exist. Not
/// RT-safe.
std::vector<int> confine_library_threads(const std::vector<int>& cpus);

/// Sets the stack size of every thread created afterwards without an explicit one (the DDS
/// library's, the logger's). glibc's default is RLIMIT_STACK (8 MiB), and mlockall makes each
/// such stack resident: twenty library threads would hold 160 MiB of RAM. Call at start-up,
/// before any thread exists. Returns false (and changes nothing) when the size is refused. Not
/// RT-safe.
bool set_default_thread_stack(std::size_t bytes);

class RtThread {
 public:
  /// `wake` is required in event mode (must outlive the thread) and ignored in periodic mode.
  /// `monitor_clock` is the clock of the monitor's check(). Validates; throws
  /// std::invalid_argument. Not RT-safe.
  RtThread(ThreadConfig config, CycleBody body, Event* wake = nullptr,
           const Clock& monitor_clock = MonoClock::instance());
  /// A thread whose body waits for its own input (see WaitingBody); config.mode must be event.
  /// Everything else (priority, CPUs, stack, prefault, memory lock, allocation guard, monitor)
  /// is the same set-up as every other RT thread. Throws std::invalid_argument. Not RT-safe.
  RtThread(ThreadConfig config, WaitingBody body, const Clock& monitor_clock = MonoClock::instance());
  ~RtThread();
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  RtThread(RtThread&&) = delete;
  RtThread& operator=(RtThread&&) = delete;

  /// Creates the thread and returns once it is set up and about to run its first cycle.
  /// Throws std::system_error when the thread cannot be created at all. Not RT-safe.
  void start();
  /// Asks the loop to end and joins it (within one period). Idempotent. Not RT-safe.
  void stop() noexcept;
  [[nodiscard]] bool running() const noexcept { return started_ && !joined_; }

  [[nodiscard]] ThreadMonitor& monitor() noexcept { return monitor_; }
  [[nodiscard]] const ThreadMonitor& monitor() const noexcept { return monitor_; }
  [[nodiscard]] const ThreadConfig& config() const noexcept { return config_; }
  /// Whether this thread really got SCHED_FIFO / its CPU set (valid after start()).
  [[nodiscard]] bool got_fifo() const noexcept { return got_fifo_; }
  [[nodiscard]] bool got_affinity() const noexcept { return got_affinity_; }

 private:
  struct Setup;  // hand-over between start() and the new thread
  static void* entry(void* self) noexcept;
  void setup_on_thread(Setup& setup) noexcept;
  void run_periodic() noexcept;
  void run_event() noexcept;
  void run_waiting() noexcept;
  void finish_cycle(CycleContext& ctx, std::uint64_t skipped) noexcept;

  ThreadConfig config_;
  CycleBody body_;
  WaitingBody waiting_;  // set: run_waiting() instead of run_event()
  Event* wake_;
  ThreadMonitor monitor_;
  pthread_t thread_{};
  Setup* setup_ = nullptr;
  bool started_ = false;
  bool joined_ = false;
  bool got_fifo_ = false;
  bool got_affinity_ = false;
  std::atomic<bool> stop_{false};
};

}  // namespace lfc::rt
