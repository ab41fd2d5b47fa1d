#pragma once
// lfc::rt::MonitorBoard: the daemon's one view of all its RT threads' faults.
//
// Register each thread's ThreadMonitor at start-up; then a supervisor (the failsafe or telemetry
// thread) calls poll() periodically: it runs every monitor's stall check and returns one 64-bit
// word with 8 bits per thread: bit (8 * index + k) is fault_at(k) of the index-th monitor added.
// faults() reads the same word without running the checks (for any other reader).
//
// Threading: add() before the threads start (not RT-safe); poll() from one supervisor thread;
// faults(), describe() from any thread. poll() and faults() are RT-safe (atomic loads only).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "lfc/rt/deadline_monitor.hpp"

namespace lfc::rt {

class MonitorBoard {
 public:
  static constexpr std::size_t kMaxThreads = 8;
  static constexpr std::size_t kBitsPerThread = 8;
  static_assert(kFaultKinds <= kBitsPerThread);

  MonitorBoard() = default;
  MonitorBoard(const MonitorBoard&) = delete;
  MonitorBoard& operator=(const MonitorBoard&) = delete;
  MonitorBoard(MonitorBoard&&) = delete;
  MonitorBoard& operator=(MonitorBoard&&) = delete;
  ~MonitorBoard() = default;

  /// Registers a monitor (must outlive the board); returns its index. Throws std::length_error
  /// past kMaxThreads. Not RT-safe.
  std::size_t add(ThreadMonitor& monitor);
  /// Runs check() on every monitor and returns the combined word. RT-safe.
  std::uint64_t poll() noexcept;
  /// The combined word from the monitors' current fault masks. RT-safe.
  [[nodiscard]] std::uint64_t faults() const noexcept;
  /// Mask of one fault kind in the combined word for the index-th thread.
  [[nodiscard]] static constexpr std::uint64_t bit(std::size_t index, Fault f) noexcept {
    return static_cast<std::uint64_t>(f) << (kBitsPerThread * index);
  }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const ThreadMonitor& at(std::size_t index) const { return *monitors_.at(index); }
  /// "pos:deadline_miss att:input_stale,stalled", or "" when `word` is 0. Not RT-safe.
  [[nodiscard]] std::string describe(std::uint64_t word) const;

 private:
  std::array<ThreadMonitor*, kMaxThreads> monitors_{};
  std::size_t count_ = 0;
};

}  // namespace lfc::rt
