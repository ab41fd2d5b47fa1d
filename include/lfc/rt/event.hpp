#pragma once
// lfc::rt::Event: a wake-up signal from one or more writer threads to ONE waiting thread, on a
// Linux eventfd. Several signals before a wait coalesce into one wake-up (a consumer of a
// latest-value buffer only needs to know "there is something new").
//
// Why eventfd and not a futex: it is a file descriptor, so a waiter can also poll() it next to a
// socket (the DDS and CAN adapters), and its semantics (a counter, reset by read) fit exactly;
// the extra cost over a raw futex is one syscall on a wake-up that already costs a context switch.
//
// Threading: signal() from any thread; wait_for() from one thread at a time.
// Failure: the constructor throws std::system_error when eventfd() fails (start-up only); the
// RT-side calls never throw and report errors as WaitResult::kError.

#include <atomic>
#include <cstdint>

namespace lfc::rt {

enum class WaitResult {
  kSignaled,  // signal() was called since the previous wake-up
  kTimeout,   // nothing arrived within the timeout
  kError,     // the poll/read failed with something other than EINTR (logged by nobody: RT side)
};

class Event {
 public:
  /// Creates the eventfd. Not RT-safe (start-up); throws std::system_error on failure.
  Event();
  ~Event();
  Event(const Event&) = delete;
  Event& operator=(const Event&) = delete;
  Event(Event&&) = delete;
  Event& operator=(Event&&) = delete;

  /// Wakes the waiter (or the next wait_for). Records mono_now_ns() as the signal time so the
  /// waiter can measure its wake-up latency. RT-safe: one non-blocking write(2), no allocation.
  void signal() noexcept;

  /// Waits up to `timeout_ns` (>= 0) for a signal and consumes it. EINTR is retried with the
  /// remaining time, counted from `started_ns` (the caller's CLOCK_MONOTONIC reading at the start
  /// of the wait) when given, else from a clock reading taken on entry. System calls: one ppoll
  /// and, when signalled, one read. RT-safe (a blocking wait is the point, there is no lock and no
  /// allocation).
  WaitResult wait_for(std::int64_t timeout_ns, std::int64_t started_ns = -1) noexcept;

  /// CLOCK_MONOTONIC time of the latest signal(), 0 before the first. Any thread; RT-safe.
  [[nodiscard]] std::int64_t last_signal_ns() const noexcept {
    return last_signal_ns_.load(std::memory_order_acquire);
  }
  /// signal() calls so far. Any thread; RT-safe.
  [[nodiscard]] std::uint64_t signals() const noexcept { return signals_.load(std::memory_order_relaxed); }
  /// The eventfd, readable when signalled (for poll() next to other descriptors).
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
  std::atomic<std::int64_t> last_signal_ns_{0};
  std::atomic<std::uint64_t> signals_{0};
};

}  // namespace lfc::rt
