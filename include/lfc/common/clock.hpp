#pragma once
// The process's one clock: CLOCK_MONOTONIC in nanoseconds. Capture stamps from the mocap
// system travel alongside as data; they are never mixed with this clock without a conversion.
// RT-safe (a vDSO call, no allocation).

#include <cstdint>
#include <ctime>

namespace lfc {

inline std::int64_t mono_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

inline std::int64_t realtime_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace lfc
