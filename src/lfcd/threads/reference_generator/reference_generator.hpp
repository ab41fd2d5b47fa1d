#pragma once
// lfcd's second RT thread: the flight state machine and the reference.
//
// Woken by each new MocapState (event mode; the timeout runs it anyway when mocap stops, so the
// failsafes see the silence). Each cycle: apply queued operator commands to the
// flight::StateMachine (answers go back on a queue), step it with the mocap, bus and supervisor
// inputs, then build the reference for its Target:
//   TAKEOFF  climb from where the vehicle stands at reference.takeoff_speed_mps to the point
//   HOLD     the point
//   MISSION  lfc::guidance::LfcGenerator on the mission's virtual leader and the obstacles from
//            DDS (the paper's reference generator); complete after the mission's duration_s
//   LAND     descend at flight.land_speed_mps below the point until the ground
// and publish ReferenceState, which wakes the position loop. Mission tracking metrics are kept
// here (the only thread that sees leader and vehicle together).
//
// Threading: cycle() on the RT thread only; metrics() copies are read through a LatestValue.
// RT-safe: no allocation after construction (obstacle storage is fixed), no locks, no I/O.

#include "lfc/dds/types.hpp"
#include "lfc/flight/state_machine.hpp"
#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/spsc_queue.hpp"
#include "lfc/rt/thread.hpp"

#include <array>

namespace lfc::lfcd {

inline constexpr std::size_t kMaxObstacles = 32;

/// Obstacles as received over DDS (plain data for the latest-value buffer).
struct ObstacleBuffer {
  struct Item {
    Arr3 pos_W_m{};
    Arr3 vel_W_mps{};
    double radius_m = 0.0;
    double zone_radius_m = 0.0;
    double half_height_m = 0.0;  ///< 0 = sphere
  };
  std::array<Item, kMaxObstacles> items{};
  std::size_t count = 0;
  std::int64_t stamp_ns = 0;
};

/// Mission tracking figures (vehicle from mocap against the virtual leader).
struct MissionMetrics {
  bool flown = false;
  double duration_s = 0.0;
  double max_deviation_m = 0.0;     ///< max |p - leader| over the mission
  double rms_tracking_error_m = 0.0;  ///< RMS |p - leader| while no zone contains the leader
  double final_error_m = 0.0;       ///< |p - leader| at mission end
  double min_clearance_m = 1e9;     ///< vehicle centre to obstacle surface, from mocap
  std::uint64_t samples = 0;
};

using CommandQueue = rt::SpscQueue<dds::CommandRequest, 16>;
using AnswerQueue = rt::SpscQueue<CommandAnswer, 16>;
using TransitionQueue = rt::SpscQueue<flight::Transition, 64>;

class ReferenceGenerator {
 public:
  struct Buffers {
    rt::LatestValue<MocapState>& mocap;
    rt::LatestValue<BusHealth>& bus;
    rt::LatestValue<SupervisorState>& supervisor;
    rt::LatestValue<ObstacleBuffer>& obstacles;
    CommandQueue& commands;
    AnswerQueue& answers;
    TransitionQueue& transitions;
    rt::LatestValue<ReferenceState>& out;
    rt::LatestValue<MissionMetrics>& metrics;
  };

  ReferenceGenerator(const DaemonConfig& config, Buffers buffers);
  /// One cycle (the RtThread body). RT-safe.
  void cycle(rt::CycleContext& ctx) noexcept;

 private:
  flight::Inputs inputs(std::int64_t now_ns, const MocapState& m, const BusHealth& b) const noexcept;
  void apply_commands(const flight::Inputs& in) noexcept;
  void build_reference(const flight::Output& o, const MocapState& m, std::int64_t now_ns, double dt_s) noexcept;
  void track_mission(const Eigen::Vector3d& p_W_m, std::size_t n_obstacles, bool mission_ended) noexcept;

  const DaemonConfig& cfg_;
  Buffers buf_;
  flight::StateMachine sm_;
  guidance::LfcGenerator lfc_;
  std::array<guidance::ObstacleState, kMaxObstacles> obstacles_{};
  ReferenceState ref_{};
  MissionMetrics metrics_{};
  double err_sq_sum_ = 0.0;
  std::uint64_t err_count_ = 0;
  std::uint32_t seen_transitions_ = 0;
  std::int64_t mission_start_ns_ = 0;
  std::int64_t last_cycle_ns_ = 0;
  bool mission_complete_ = false;
  Eigen::Vector3d leader_pos_W_m_ = Eigen::Vector3d::Zero();
};

}  // namespace lfc::lfcd
