#pragma once
// lfcd's second RT thread: the flight state machine and the reference.
//
// Woken by each new MocapState (event mode; the timeout runs it anyway when mocap stops, so the
// failsafes see the silence). A thin shell over ReferenceStage (reference_stage.hpp, where the
// work is): each cycle it reads the mocap, bus, supervisor, obstacle and fleet buffers and the queued
// operator commands, steps the stage at the cycle's wake-up time, and hands on what it produced:
// the answers and the transition on their queues, the mission metrics, and the ReferenceState,
// stamped as generated just before its hand-over, which wakes the position loop.
//
// Threading: cycle() on the RT thread only. RT-safe: no allocation after construction, no locks,
// no I/O.

#include "lfc/dds/types.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/lfcd/shared_state.hpp"
#include "lfc/rt/latest_value.hpp"
#include "lfc/rt/spsc_queue.hpp"
#include "lfc/rt/thread.hpp"
#include "reference_stage.hpp"

#include <array>

namespace lfc::lfcd {

using CommandQueue = rt::SpscQueue<command::CommandRequest, kCommandQueueDepth>;
using AnswerQueue = rt::SpscQueue<CommandAnswer, kCommandQueueDepth>;
using TransitionQueue = rt::SpscQueue<flight::Transition, 64>;

class ReferenceGenerator {
 public:
  struct Buffers {
    rt::LatestValue<MocapState>& mocap;
    rt::LatestValue<BusHealth>& bus;
    rt::LatestValue<SupervisorState>& supervisor;
    rt::LatestValue<ObstacleSet>& obstacles;
    CommandQueue& commands;
    AnswerQueue& answers;
    TransitionQueue& transitions;
    rt::LatestValue<ReferenceState>& out;
    rt::LatestValue<MissionMetrics>& metrics;
    rt::LatestValue<FleetView>* fleet;  ///< the other vehicles' odometry; null: no fleet
  };

  ReferenceGenerator(const DaemonConfig& config, Buffers buffers);
  /// One cycle (the RtThread body). RT-safe.
  void cycle(rt::CycleContext& ctx) noexcept;

 private:
  Buffers buf_;
  ReferenceStage stage_;
  // Scratch copies of the buffers, members so that a cycle's stack stays small.
  MocapState mocap_{};
  SupervisorState supervisor_{};
  ObstacleSet obstacles_{};
  std::uint64_t obstacles_version_ = 0;  ///< of the set in obstacles_ (0: none read yet)
  FleetView fleet_{};
  std::uint64_t fleet_version_ = 0;
  std::array<command::CommandRequest, kCommandQueueDepth> commands_{};
};

}  // namespace lfc::lfcd
