#pragma once
// lfcd's third RT thread: the position loop. Woken by each ReferenceState; a thin shell over
// PositionStage (position_stage.hpp, where the work is): it steps the stage on the new reference
// at the cycle's wake-up time and publishes the AttitudeCommand, stamped as done just before its
// hand-over, which wakes the CAN interface.
//
// Threading: cycle() on the RT thread only. RT-safe: no allocation, locks or I/O.

#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/thread.hpp"
#include "position_stage.hpp"

namespace lfc::lfcd {

class PositionLoop {
 public:
  PositionLoop(const DaemonConfig& config, rt::LatestValue<ReferenceState>& in, rt::LatestValue<AttitudeCommand>& out);
  void cycle(rt::CycleContext& ctx) noexcept;
  [[nodiscard]] double hover_thrust_N() const noexcept { return stage_.hover_thrust_N(); }

 private:
  rt::LatestValue<ReferenceState>& in_;
  rt::LatestValue<AttitudeCommand>& out_;
  PositionStage stage_;
};

}  // namespace lfc::lfcd
