#pragma once
// The reference stage's inputs of a healthy vehicle, shared by the stage's tests: a mocap sample
// and a bus report with the flight controller and the ESCs online and fresh.
#include "threads/reference_generator/reference_stage.hpp"

#include <cstdint>

namespace lfc::test {

/// `mocap` received `mocap_age_ns` before `now` (valid then, 100 Hz), and a bus report 1 ms old
/// with the FC, its attitude and the ESCs online and healthy, its ahrs.Solution 3 ms old. The
/// caller adds commands, obstacles, the fleet.
inline lfcd::ReferenceInputs healthy_inputs(MocapState& mocap, std::int64_t now, std::int64_t mocap_age_ns) {
  constexpr std::int64_t kMs = 1'000'000;
  mocap.receive_ns = now - mocap_age_ns;
  mocap.vel_valid = true;
  mocap.valid_at_ns = mocap.receive_ns;
  mocap.rate_hz = 100.0;
  lfcd::ReferenceInputs in;
  in.mocap = &mocap;
  in.bus.attitude_online = true;
  in.bus.fc_node_online = true;
  in.bus.escs_online = true;
  in.bus.escs_healthy = true;
  in.bus.stamp_ns = now - 1 * kMs;
  in.bus.ahrs_stamp_ns = now - 3 * kMs;
  return in;
}

}  // namespace lfc::test
