#pragma once
// lfcd's command thread (not real-time): DDS in and acknowledgements out.
//   - rt/lfc/command: validated by lfc::dds::CommandSubscriber (bad ones are answered there);
//     a start_trajectory naming another trajectory than the configured mission is rejected here;
//     the rest are queued to the reference generator; a kill also sets OutputOverride::kill and wakes the
//     CAN interface at once, so the stop does not wait for the next mocap sample;
//   - answers from the state machine -> rt/lfc/command_ack (with the reason when rejected); an
//     accepted disarm clears the kill override;
//   - obstacles (dds::ObstacleInput, dds.obstacles.source): the ObstacleArray on rt/lfc/obstacles
//     (bad arrays are reported and ignored) and/or the obstacle bodies' PoseStamped topics
//     (dds.obstacles.bodies; each through the vehicle's mocap filter), merged into the
//     ObstacleSet the reference generator reads; written whenever it changes. A body without a
//     pose for dds.obstacles.body_timeout_ms is dropped with one log line; its first pose, and its
//     return, are logged too; rejected body samples are counted and logged at most once a second
//     per body. This thread is not real-time: its log lines go to spdlog directly.
//   - a fleet vehicle (fleet.name): the fleet's FleetCommands on fleet.command_topic (those
//     addressed to this vehicle, through the same checks; a start_trajectory must carry a
//     start_time inside [now - dds.commands.stamp_window_ms, now + fleet.max_start_delay_s], its
//     own start_trajectory on rt/<name>/lfc/command is refused: a formation starts together),
//     and every other member's odometry (rt/<member>/lfc/odom) through a NeighbourTable
//     (lfc/lfcd/fleet.hpp) into the FleetView the reference generator reads; arm is refused
//     while a member has never been heard. A member turning stale or fresh again, and rejected
//     odometry samples, are logged (at most once a second per member for rejections).
// Threading: its own std::thread, blocked on a DDS WaitSet (commands, obstacles, a guard for
// shutdown; woken in time for the next body to expire), so a command is handled as soon as it
// arrives; start()/stop() from main. obstacles() may be read once the thread is stopped.

#include "lfc/dds/command_subscriber.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/obstacle_input.hpp"
#include "lfc/lfcd/fleet.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/rt/event.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace lfc::lfcd {

class CommandIo {
 public:
  /// `mocap_participant`: where the obstacle bodies' poses are read (`participant`, or the
  /// unauthenticated one of dds.security.mocap open).
  CommandIo(dds::Participant& participant, dds::Participant& mocap_participant, const DaemonConfig& config,
            CommandQueue& commands, AnswerQueue& answers, rt::LatestValue<ObstacleSet>& obstacles, rt::LatestValue<OutputOverride>& override_out,
            rt::Event& can_wake, rt::LatestValue<FleetView>* fleet_out = nullptr);
  ~CommandIo();
  CommandIo(const CommandIo&) = delete;
  CommandIo& operator=(const CommandIo&) = delete;

  void start();
  void stop();
  /// What commands are validated against: dds.commands (limits, replay protection).
  [[nodiscard]] const command::CommandLimits& command_limits() const noexcept { return commands_in_.limits(); }
  /// The override (kill / shutdown) as last written here; the supervisor sets shutdown.
  void set_shutdown() noexcept;
  /// The obstacle input (counters, bodies); read it after stop().
  [[nodiscard]] const dds::ObstacleInput& obstacles() const noexcept { return obstacles_in_; }
  /// One line per body (and the array) with what arrived over the run; after stop().
  void log_obstacle_summary() const;
  /// The fleet's odometry table (counters per member); read it after stop(). Null: no fleet.
  [[nodiscard]] const NeighbourTable* neighbours() const noexcept { return neighbours_.get(); }
  [[nodiscard]] const dds::CommandSubscriber& command_input() const noexcept { return commands_in_; }
  /// One line per fleet member with what arrived over the run; after stop().
  void log_fleet_summary() const;

 private:
  void loop();
  void poll_obstacles();
  void poll_fleet();
  /// A reason to refuse `req` on a fleet vehicle before the state machine sees it ("" = none).
  std::string fleet_refusal(command::CommandRequest& req) const;

  const FleetConfig& fleet_cfg_;
  double stamp_window_ms_;
  dds::CommandSubscriber commands_in_;
  dds::ObstacleInput obstacles_in_;
  std::string mission_name_;
  CommandQueue& commands_;
  AnswerQueue& answers_;
  rt::LatestValue<ObstacleSet>& obstacles_;
  rt::LatestValue<OutputOverride>& override_;
  rt::Event& can_wake_;
  OutputOverride ov_{};
  std::atomic<bool> shutdown_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition wake_;
  ObstacleSet obstacle_set_{};
  std::uint64_t bad_arrays_logged_ = 0;
  std::uint64_t rejections_logged_ = 0;  // commands CommandSubscriber rejected itself
  std::vector<std::uint64_t> body_rejects_logged_;  // per body, sized at construction
  std::vector<std::int64_t> body_reject_log_ns_;
  // The fleet (all empty without fleet.name).
  rt::LatestValue<FleetView>* fleet_out_;
  std::unique_ptr<NeighbourTable> neighbours_;
  std::vector<std::unique_ptr<dds::Reader<nav_msgs::msg::OdometryPubSubType>>> odom_in_;
  nav_msgs::msg::Odometry odom_sample_;
  std::array<guidance::FleetMember, kMaxNeighbours> fleet_scratch_{};
  std::uint32_t stale_logged_ = 0;      ///< members last logged stale
  std::uint32_t heard_logged_ = 0;      ///< members whose first sample was logged
  std::uint32_t fresh_seen_ = 0;        ///< members judged fresh at least once
  std::array<std::uint64_t, kMaxNeighbours> odom_rejects_logged_{};
  std::array<std::int64_t, kMaxNeighbours> odom_reject_log_ns_{};
};

}  // namespace lfc::lfcd
