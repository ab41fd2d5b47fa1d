#pragma once
// Test helper shared by the mocap tests: a RawPose as the DDS reader would hand it over.
#include "lfc/mocap/filter.hpp"

#include <cstdint>

namespace lfc::mocap::test {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 5'000'000'000LL;                      // monotonic
constexpr std::int64_t kRealOffset = 1'700'000'000'000'000'000LL;  // realtime - monotonic

/// A pose captured at capture_mono (its header in realtime) and received `latency_ns` later.
inline RawPose raw_at(const Eigen::Vector3d& p, std::int64_t capture_mono, std::int64_t latency_ns) {
  RawPose r;
  r.pos_m = p;
  r.capture_realtime_ns = capture_mono + kRealOffset;
  r.receive_mono_ns = capture_mono + latency_ns;
  r.receive_realtime_ns = r.receive_mono_ns + kRealOffset;
  return r;
}

}  // namespace lfc::mocap::test
