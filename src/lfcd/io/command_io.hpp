#pragma once
// lfcd's command thread (not real-time): DDS in and acknowledgements out.
//   - rt/lfc/command: validated by lfc::dds::CommandSubscriber (bad ones are answered there);
//     a start_trajectory naming another trajectory than the configured mission is rejected here;
//     the rest are queued to the reference generator; a kill also sets OutputOverride::kill and wakes the
//     CAN interface at once, so the stop does not wait for the next mocap sample;
//   - answers from the state machine -> rt/lfc/command_ack (with the reason when rejected); an
//     accepted disarm clears the kill override;
//   - rt/lfc/obstacles -> ObstacleSet (bad arrays are reported and ignored).
// Threading: its own std::thread, blocked on a DDS WaitSet (commands, obstacles, a guard for
// shutdown), so a command is handled as soon as it arrives; start()/stop() from main.

#include "lfc/dds/command_subscriber.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/lfcd/daemon_config.hpp"
#include "lfc/rt/event.hpp"
#include "threads/reference_generator/reference_generator.hpp"

#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include <atomic>
#include <string>
#include <thread>

namespace lfc::lfcd {

class CommandIo {
 public:
  CommandIo(dds::Participant& participant, const DaemonConfig& config, CommandQueue& commands, AnswerQueue& answers,
            rt::LatestValue<ObstacleSet>& obstacles, rt::LatestValue<OutputOverride>& override_out,
            rt::Event& can_wake);
  ~CommandIo();
  CommandIo(const CommandIo&) = delete;
  CommandIo& operator=(const CommandIo&) = delete;

  void start();
  void stop();
  /// The override (kill / shutdown) as last written here; the supervisor sets shutdown.
  void set_shutdown() noexcept;

 private:
  void loop();
  void poll_obstacles();

  dds::CommandSubscriber commands_in_;
  dds::Reader<lfc_msgs::msg::ObstacleArrayPubSubType> obstacles_in_;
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
  lfc_msgs::msg::ObstacleArray obstacle_msg_;
  std::uint64_t bad_obstacles_ = 0;
};

}  // namespace lfc::lfcd
