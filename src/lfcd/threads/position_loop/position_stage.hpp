#pragma once
// PositionStage: the position loop's work (the paper's navigation layer u_p) as a pure step,
// without threads, buffers or clocks; the RT shell is position_loop.hpp.
//
// step(reference, now): for Action::kTrack it runs lfc::control::PositionController on the
// reference and the mocap state that produced it, giving collective thrust and desired
// attitude, and keeps a low-pass hover-thrust estimate. For Action::kLevelDescend (stale or lost
// mocap) it commands a level attitude and the flight::LevelDescent thrust, started from the last
// vertical velocity and hover estimate. kIdle and kMotorsOff give idle and stop commands. dt is
// taken from the mocap stamps the references were built on (the plant's clock), else from the
// step times, clamped to [1, 50] ms.
//
// Threading: one caller. RT-safe: no allocation, locks, I/O or clock reads.

#include "lfc/control/position_controller.hpp"
#include "lfc/flight/level_descent.hpp"
#include "lfc/lfcd/stage_config.hpp"
#include "lfc/lfcd/shared_state.hpp"

namespace lfc::lfcd {

class PositionStage {
 public:
  explicit PositionStage(const StageConfig& config);
  /// The command for reference `r` at now_ns (CLOCK_MONOTONIC); position_done_ns is left for
  /// the shell to stamp. Valid until the next step. RT-safe.
  const AttitudeCommand& step(const ReferenceState& r, std::int64_t now_ns) noexcept;
  [[nodiscard]] double hover_thrust_N() const noexcept { return hover_N_; }

 private:
  const StageConfig& cfg_;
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
