#pragma once
// ReferenceStage: the reference generator's work as a pure step, without threads, buffers or
// clocks (the RT shell, reference_generator.hpp, reads the buffers, calls step() and hands the
// results on).
//
// step(inputs, now): applies the operator commands in `inputs` to the flight::StateMachine,
// steps it with the mocap, bus and supervisor inputs, then builds the reference for its Target:
//   TAKEOFF  climb from where the vehicle stands at reference.takeoff_speed_mps to the point
//   HOLD     the point
//   MISSION  lfc::guidance::LfcGenerator on the mission's virtual leader and the obstacles
//            (the paper's reference generator); complete after the mission's duration_s. A
//            fleet vehicle steps the fleet law (lfc/lfcd/fleet.hpp: the others from their
//            odometry, fresh ones as consensus neighbours and moving obstacles, stale ones as
//            grown obstacles), and a fleet start_trajectory's start_mono_ns is the leader's t = 0
//            (before it the leader waits at L(0); after it the leader is L(now - start)).
//   LAND     descend at flight.land_speed_mps below the point until the ground
// and keeps the mission tracking metrics (the only place that sees leader and vehicle together).
//
// Threading: one caller. RT-safe: no allocation after construction (obstacle storage and the
// answers are fixed arrays), no locks, no I/O, no clock reads.

#include "lfc/command/command.hpp"
#include "lfc/flight/state_machine.hpp"
#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/lfcd/stage_config.hpp"
#include "lfc/lfcd/shared_state.hpp"

#include <array>
#include <span>

namespace lfc::lfcd {

inline constexpr std::size_t kCommandQueueDepth = 16;


/// Mission tracking figures (vehicle from mocap against the virtual leader).
struct MissionMetrics {
  bool flown = false;
  double duration_s = 0.0;
  double max_deviation_m = 0.0;     ///< max |p - leader| over the mission
  double rms_tracking_error_m = 0.0;  ///< RMS |p - leader| while no zone contains the leader
  double final_error_m = 0.0;       ///< |p - leader| at mission end
  double min_clearance_m = 1e9;     ///< vehicle centre to obstacle surface, from mocap
  std::uint64_t barrier_steps = 0;  ///< steps in which the keep-out barrier corrected the rate
  std::uint64_t overrun_steps = 0;  ///< steps with an obstacle the reference could not escape
  std::uint64_t samples = 0;
  // A fleet vehicle (fleet.name set): its slot L + d_i stands for the leader above.
  double min_neighbour_distance_m = 1e9;  ///< centre to centre, to every known neighbour, from mocap
  std::uint64_t stale_neighbour_steps = 0;  ///< steps with at least one stale neighbour
  std::uint64_t unheard_neighbour_steps = 0;  ///< steps with a neighbour never heard (not avoided)
};

/// What one step looks at. A null pointer: that buffer has never been written.
struct ReferenceInputs {
  const MocapState* mocap = nullptr;
  BusHealth bus{};  ///< default (stamp_ns 0): the CAN thread has not reported
  const SupervisorState* supervisor = nullptr;
  const ObstacleSet* obstacles = nullptr;
  std::span<const command::CommandRequest> commands{};  ///< at most kCommandQueueDepth are answered
  const FleetView* fleet = nullptr;  ///< the other vehicles' odometry (fleet.name set)
};

/// What one step produced: the reference by value, the spans and the metrics pointer valid
/// until the next step.
struct ReferenceOutputs {
  ReferenceState reference;          ///< generated_ns is left for the shell to stamp
  std::span<const CommandAnswer> answers;  ///< one per command, in order
  std::span<const flight::Transition> transitions;  ///< this step's, oldest first (commands, then failsafes)
  const MissionMetrics* metrics;           ///< updated this step (MISSION), or null
};

class ReferenceStage {
 public:
  explicit ReferenceStage(const StageConfig& config);

  /// One cycle at now_ns (CLOCK_MONOTONIC). RT-safe.
  ReferenceOutputs step(const ReferenceInputs& in, std::int64_t now_ns) noexcept;

  /// The state machine's inputs for these readings at now_ns (exposed for tests). RT-safe.
  [[nodiscard]] flight::Inputs judge(const ReferenceInputs& in, std::int64_t now_ns) const noexcept;

 private:
  void answer(std::span<const command::CommandRequest> commands, const flight::Inputs& in) noexcept;
  void build_reference(const flight::Output& o, const MocapState& m, const ObstacleSet* obstacles,
                       std::int64_t now_ns, double dt_s) noexcept;
  bool track_mission(const Eigen::Vector3d& p_W_m, std::size_t n_obstacles, bool mission_ended) noexcept;

  const StageConfig& cfg_;
  flight::StateMachine sm_;
  guidance::LfcGenerator lfc_;
  std::array<guidance::ObstacleState, kMaxObstacles> obstacles_{};
  std::array<CommandAnswer, kCommandQueueDepth> answers_{};
  std::size_t answer_count_ = 0;
  ReferenceState ref_{};
  MissionMetrics metrics_{};
  bool metrics_updated_ = false;
  double err_sq_sum_ = 0.0;
  std::uint64_t err_count_ = 0;
  std::uint32_t seen_transitions_ = 0;
  std::array<flight::Transition, flight::Output::kRecent> new_transitions_{};
  std::int64_t mission_start_ns_ = 0;
  std::int64_t last_cycle_ns_ = 0;
  bool mission_complete_ = false;
  Eigen::Vector3d leader_pos_W_m_ = Eigen::Vector3d::Zero();
  std::int64_t pending_start_ns_ = 0;  ///< an accepted fleet start_trajectory's leader t = 0
  bool mission_pending_ = false;       ///< a start_trajectory was accepted: the next entry starts anew
  std::array<guidance::FleetMember, kMaxNeighbours> fleet_members_{};
  FleetJudgement fleet_judgement_{};
};

}  // namespace lfc::lfcd
