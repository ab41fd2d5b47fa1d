#pragma once
// lfc::rt::Clock: the time source of the deadline monitor's supervisor checks, injectable so
// tests can drive time by hand (FakeClock). Production code uses MonoClock (lfc::mono_now_ns).
// now_ns() is RT-safe for both implementations.

#include <atomic>
#include <cstdint>

#include "lfc/common/clock.hpp"

namespace lfc::rt {

class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  Clock(Clock&&) = delete;
  Clock& operator=(Clock&&) = delete;
  virtual ~Clock() = default;
  /// CLOCK_MONOTONIC-like nanoseconds. Any thread; RT-safe.
  [[nodiscard]] virtual std::int64_t now_ns() const noexcept = 0;
};

class MonoClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const noexcept override { return mono_now_ns(); }
  /// The process-wide instance (stateless).
  static const MonoClock& instance() noexcept {
    static const MonoClock clock;
    return clock;
  }
};

/// A clock that only moves when told to. Thread-safe.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(std::int64_t start_ns = 0) noexcept : now_(start_ns) {}
  [[nodiscard]] std::int64_t now_ns() const noexcept override { return now_.load(std::memory_order_acquire); }
  void set_ns(std::int64_t t_ns) noexcept { now_.store(t_ns, std::memory_order_release); }
  void advance_ns(std::int64_t dt_ns) noexcept { now_.fetch_add(dt_ns, std::memory_order_acq_rel); }

 private:
  std::atomic<std::int64_t> now_;
};

}  // namespace lfc::rt
