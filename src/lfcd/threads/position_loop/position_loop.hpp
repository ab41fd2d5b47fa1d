#pragma once
// lfcd's third RT thread: the position loop (the paper's navigation layer u_p).
//
// Woken by each ReferenceState. For Action::kTrack it runs lfc::control::PositionController on
// the reference and the mocap state that produced it, giving collective thrust and desired
// attitude, and keeps a low-pass hover-thrust estimate. For Action::kLevelDescend (stale or lost
// mocap) it commands a level attitude and the flight::LevelDescent thrust, started from the last
// vertical velocity and hover estimate. kIdle and kMotorsOff give idle and stop commands. The
// AttitudeCommand it publishes wakes the CAN interface.
//
// Threading: cycle() on the RT thread only. RT-safe: no allocation, locks or I/O.

#include "lfc/control/position_controller.hpp"
#include "lfc/flight/level_descent.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"

namespace lfc::lfcd {

class PositionLoop {
 public:
  PositionLoop(const DaemonConfig& config, rt::LatestValue<ReferenceState>& in, rt::LatestValue<AttitudeCommand>& out);
  void cycle(rt::CycleContext& ctx) noexcept;
  [[nodiscard]] double hover_thrust_N() const noexcept { return hover_N_; }

 private:
  const DaemonConfig& cfg_;
  rt::LatestValue<ReferenceState>& in_;
  rt::LatestValue<AttitudeCommand>& out_;
  control::PositionController ctl_;
  flight::LevelDescent descent_;
  AttitudeCommand cmd_{};
  flight::Action last_action_ = flight::Action::kMotorsOff;
  std::int64_t last_valid_at_ns_ = 0;
  std::int64_t last_cycle_ns_ = 0;
  double hover_N_ = 0.0;
  double max_thrust_N_ = 0.0;
  double yaw_hold_rad_ = 0.0;
};

}  // namespace lfc::lfcd
