#include "command_io.hpp"

#include "lfc/dds/conversions.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

namespace lfc::lfcd {

CommandIo::CommandIo(dds::Participant& participant, const DaemonConfig& config, CommandQueue& commands,
                     AnswerQueue& answers, rt::LatestValue<ObstacleSet>& obstacles,
                     rt::LatestValue<OutputOverride>& override_out, rt::Event& can_wake)
    : commands_in_(participant, config.dds.topics, dds::CommandLimits{}),
      obstacles_in_(participant, config.dds.topics.obstacles, dds::QosClass::Stream),
      mission_name_(config.mission_name),
      commands_(commands),
      answers_(answers),
      obstacles_(obstacles),
      override_(override_out),
      can_wake_(can_wake) {
  override_.write(ov_);
  waitset_.attach_condition(commands_in_.condition());
  auto& obstacle_condition = obstacles_in_.get()->get_statuscondition();
  obstacle_condition.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
  waitset_.attach_condition(obstacle_condition);
  waitset_.attach_condition(wake_);
}

CommandIo::~CommandIo() { stop(); }

void CommandIo::start() { thread_ = std::thread([this] { loop(); }); }

void CommandIo::stop() {
  stop_.store(true);
  wake_.set_trigger_value(true);
  if (thread_.joinable()) thread_.join();
}

void CommandIo::set_shutdown() noexcept {
  // Written from the supervisor; the loop copies it into every override it writes afterwards.
  shutdown_.store(true);
  wake_.set_trigger_value(true);
}

void CommandIo::poll_obstacles() {
  eprosima::fastdds::dds::SampleInfo info;
  while (obstacles_in_.take(obstacle_msg_, info)) {
    if (!info.valid_data) continue;
    dds::ObstacleSet set;
    const char* why = dds::obstacles_from_msg(obstacle_msg_, set);
    if (why != nullptr) {
      if (bad_obstacles_++ % 50 == 0) spdlog::warn("obstacles: array ignored: {} ({} so far)", why, bad_obstacles_);
      continue;
    }
    obstacles_.write(set);  // as taken: one obstacle form from DDS to the guidance's edge
  }
}

void CommandIo::loop() {
  while (!stop_.load()) {
    if (shutdown_.load() && !ov_.shutdown) {
      ov_.shutdown = true;
      override_.write(ov_);
      can_wake_.signal();
    }
    dds::CommandRequest req;
    while (commands_in_.poll(req)) {
      spdlog::info("command {} (id {})", dds::to_string(req.kind), req.request_id);
      if (req.kind == dds::CommandKind::Kill) {
        ov_.kill = true;
        override_.write(ov_);
        can_wake_.signal();  // stop frames go out now, not at the next mocap sample
      }
      if (req.kind == dds::CommandKind::StartTrajectory && req.trajectory.view() != mission_name_) {
        // One mission per daemon (config `mission:`): a different name is a mistake, not a request.
        const std::string why = "rejected: unknown trajectory '" + std::string(req.trajectory.view()) +
                                "': this daemon flies '" + mission_name_ + "' (config mission:)";
        commands_in_.ack(req, false, why);
        spdlog::warn("command {} (id {}) {}", dds::to_string(req.kind), req.request_id, why);
        continue;
      }
      if (!commands_.try_push(req)) {
        commands_in_.ack(req, false, "rejected: command queue full");
        spdlog::warn("command {} (id {}) rejected: command queue full", dds::to_string(req.kind), req.request_id);
      }
    }
    while (CommandAnswer* a = answers_.front()) {
      dds::CommandRequest r;
      r.request_id = a->request_id;
      r.raw_kind = a->raw_kind;
      commands_in_.ack(r, a->accepted, a->reason);
      if (a->accepted) {
        spdlog::info("command id {} accepted: {}", a->request_id, a->reason);
      } else {
        spdlog::warn("command id {} {}", a->request_id, a->reason);
      }
      if (a->accepted && a->raw_kind == static_cast<std::uint8_t>(dds::CommandKind::Disarm) && ov_.kill) {
        ov_.kill = false;  // KILLED -> DISARMED: the operator reset the kill
        override_.write(ov_);
      }
      answers_.pop();
    }
    poll_obstacles();
    eprosima::fastdds::dds::ConditionSeq active;
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
    wake_.set_trigger_value(false);
  }
}

}  // namespace lfc::lfcd
