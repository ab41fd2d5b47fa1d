#include "command_io.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <limits>

namespace lfc::lfcd {

namespace {
// The fleet's command topic as this vehicle reads it (null without a fleet).
std::unique_ptr<dds::FleetCommandAddress> fleet_address(const FleetConfig& f) {
  if (!f.enabled()) return nullptr;
  auto a = std::make_unique<dds::FleetCommandAddress>();
  a->topic = f.command_topic;
  a->self = f.name;
  a->roster.push_back(f.name);
  for (const FleetMemberConfig& m : f.members) a->roster.push_back(m.name);
  return a;
}
}  // namespace

CommandIo::CommandIo(dds::Participant& participant, dds::Participant& mocap_participant, const DaemonConfig& config,
                     CommandQueue& commands,
                     AnswerQueue& answers, rt::LatestValue<ObstacleSet>& obstacles,
                     rt::LatestValue<OutputOverride>& override_out, rt::Event& can_wake,
                     rt::LatestValue<FleetView>* fleet_out)
    : fleet_cfg_(config.fleet),
      stamp_window_ms_(config.dds.command_limits.replay.stamp_window_ms),
      commands_in_(participant, config.dds.topics, config.dds.command_limits, fleet_address(config.fleet).get()),
      obstacles_in_(participant, mocap_participant, config.dds.topics.obstacles, config.dds.obstacles, config.dds.mocap),
      mission_name_(config.mission_name),
      commands_(commands),
      answers_(answers),
      obstacles_(obstacles),
      override_(override_out),
      can_wake_(can_wake),
      fleet_out_(fleet_out) {
  override_.write(ov_);
  waitset_.attach_condition(commands_in_.condition());
  if (fleet_cfg_.enabled()) {
    waitset_.attach_condition(*commands_in_.fleet_condition());
    neighbours_ = std::make_unique<NeighbourTable>(fleet_cfg_);
    std::string names;
    for (const FleetMemberConfig& m : fleet_cfg_.members) {
      const std::string topic = vehicle_topic_prefix(m.name) + "/odom";
      odom_in_.push_back(
          std::make_unique<dds::Reader<nav_msgs::msg::OdometryPubSubType>>(participant, topic, dds::QosClass::Stream));
      odom_in_.back()->get()->get_statuscondition().set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
      waitset_.attach_condition(odom_in_.back()->get()->get_statuscondition());
      names += (names.empty() ? "" : ", ") + m.name + (m.neighbour ? " (neighbour)" : "") + " on " + topic;
    }
    spdlog::info("fleet: vehicle {} (offset {:.2f} {:.2f} {:.2f} m, graph {}), commands also on {}; members: {}",
                 fleet_cfg_.name, fleet_cfg_.offset_m[0], fleet_cfg_.offset_m[1], fleet_cfg_.offset_m[2],
                 scenario::to_string(fleet_cfg_.graph), fleet_cfg_.command_topic, names.empty() ? "none" : names);
    if (fleet_out_ != nullptr) fleet_out_->write(neighbours_->view());
  }
  obstacles_in_.attach(waitset_);
  waitset_.attach_condition(wake_);
  body_rejects_logged_.assign(obstacles_in_.body_count(), 0);
  body_reject_log_ns_.assign(obstacles_in_.body_count(), 0);
  const dds::ObstacleInputConfig& oc = obstacles_in_.config();
  std::string bodies;
  for (std::size_t i = 0; i < obstacles_in_.body_count(); ++i) {
    const dds::ObstacleBodyConfig& b = obstacles_in_.body_config(i);
    bodies += (i == 0 ? "" : ", ") + std::to_string(b.shape.id) + " on " + b.topic;
  }
  spdlog::info("obstacles: source {}: array {}, {} bod{}{}{} (body_timeout_ms {}){}", dds::to_string(oc.source),
               oc.reads_array() ? config.dds.topics.obstacles : std::string("not read"), obstacles_in_.body_count(),
               obstacles_in_.body_count() == 1 ? "y" : "ies", bodies.empty() ? "" : ": ", bodies, oc.body_timeout_ms,
               oc.source == dds::ObstacleSource::Array && !oc.bodies.empty()
                   ? " (" + std::to_string(oc.bodies.size()) + " configured bodies not read)"
                   : std::string());
}

CommandIo::~CommandIo() {
  stop();
  obstacles_in_.detach(waitset_);
  for (auto& r : odom_in_) waitset_.detach_condition(r->get()->get_statuscondition());
  if (auto* c = commands_in_.fleet_condition()) waitset_.detach_condition(*c);
}

void CommandIo::poll_fleet() {
  if (!neighbours_) return;
  const std::int64_t now = mono_now_ns();
  bool changed = false;
  eprosima::fastdds::dds::SampleInfo info;
  for (std::size_t i = 0; i < odom_in_.size(); ++i) {
    while (odom_in_[i]->take(odom_sample_, info)) {
      const dds::StateOut st = dds::state_from_msg(odom_sample_);
      const NeighbourVerdict v = neighbours_->offer(i, st.stamp_ns, st.pos_W_m, st.vel_W_mps, now);
      changed = changed || v == NeighbourVerdict::accepted;
    }
    const NeighbourCounters& k = neighbours_->counters(i);
    const std::uint64_t rejected = k.received - k.accepted;
    if (rejected > odom_rejects_logged_[i] && now - odom_reject_log_ns_[i] >= 1'000'000'000LL) {
      spdlog::warn("fleet: {}: {} odometry sample(s) rejected ({} in total: nonfinite {}, future {}, out_of_order {})",
                   fleet_cfg_.members[i].name, rejected - odom_rejects_logged_[i], rejected, k.nonfinite, k.future,
                   k.out_of_order);
      odom_rejects_logged_[i] = rejected;
      odom_reject_log_ns_[i] = now;
    }
  }
  if (changed && fleet_out_ != nullptr) fleet_out_->write(neighbours_->view());
  // The same rule the reference generator applies, at this thread's clock, for the log.
  const FleetJudgement j = judge_fleet(fleet_cfg_, neighbours_->view(), now, fleet_scratch_);
  const std::uint32_t heard = ~neighbours_->never_heard() & ((1U << neighbours_->size()) - 1U);
  for (std::size_t i = 0; i < neighbours_->size(); ++i) {
    const std::uint32_t bit = 1U << i;
    const NeighbourSample& ns = neighbours_->view().items[i];
    if ((heard & bit) != 0 && (heard_logged_ & bit) == 0) {
      spdlog::info("fleet: {} heard at ({:.2f}, {:.2f}, {:.2f}) m", fleet_cfg_.members[i].name, ns.pos_W_m[0],
                   ns.pos_W_m[1], ns.pos_W_m[2]);
    }
    if ((j.stale_mask & bit) == 0) fresh_seen_ |= bit;
    // Stale is news once the member has been fresh (its first sample alone has no rate yet).
    if ((j.stale_mask & bit) != 0 && (stale_logged_ & bit) == 0 && (fresh_seen_ & bit) != 0) {
      spdlog::warn("fleet: {} stale (odometry {:.0f} ms old, {:.1f} Hz; fleet.stale_ms {}, min_rate_hz {}): kept as an "
                   "obstacle at ({:.2f}, {:.2f}, {:.2f}) m, its radius growing",
                   fleet_cfg_.members[i].name, static_cast<double>(now - ns.stamp_ns) * 1e-6, ns.rate_hz,
                   fleet_cfg_.stale_ms, fleet_cfg_.min_rate_hz, ns.pos_W_m[0], ns.pos_W_m[1], ns.pos_W_m[2]);
    } else if ((j.stale_mask & bit) == 0 && (stale_logged_ & bit) != 0) {
      spdlog::info("fleet: {} fresh again", fleet_cfg_.members[i].name);
    }
  }
  heard_logged_ = heard;
  stale_logged_ = j.stale_mask & fresh_seen_;
}

std::string CommandIo::fleet_refusal(command::CommandRequest& req) const {
  if (!fleet_cfg_.enabled()) return {};
  if (req.kind == command::CommandKind::Arm && neighbours_->never_heard() != 0) {
    std::string missing;
    for (std::size_t i = 0; i < neighbours_->size(); ++i) {
      if ((neighbours_->never_heard() & (1U << i)) != 0) missing += (missing.empty() ? "" : ", ") + fleet_cfg_.members[i].name;
    }
    return "rejected: fleet member(s) never heard (no odometry): " + missing;
  }
  if (req.kind != command::CommandKind::StartTrajectory) return {};
  if (!req.fleet) {
    return "rejected: a fleet vehicle starts its mission only with the others: a start_trajectory on " +
           fleet_cfg_.command_topic + " with start_time";
  }
  std::string why;
  if (!check_fleet_start(req.start_realtime_ns, realtime_now_ns(), stamp_window_ms_, fleet_cfg_.max_start_delay_s, why)) {
    return "rejected: " + why;
  }
  req.start_mono_ns = dds::realtime_to_mono_ns(req.start_realtime_ns);
  return {};
}

void CommandIo::log_fleet_summary() const {
  if (!neighbours_) return;
  spdlog::info("fleet: {} fleet command(s) read, {} for others, {} malformed", commands_in_.fleet_received(),
               commands_in_.fleet_not_addressed(), commands_in_.fleet_malformed());
  for (std::size_t i = 0; i < neighbours_->size(); ++i) {
    const NeighbourCounters& k = neighbours_->counters(i);
    spdlog::info("fleet: {}: {} odometry samples received, {} accepted (nonfinite {}, future {}, out_of_order {})",
                 fleet_cfg_.members[i].name, k.received, k.accepted, k.nonfinite, k.future, k.out_of_order);
  }
}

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
  const std::int64_t now = mono_now_ns();
  const dds::ObstacleInput::PollResult r = obstacles_in_.poll(obstacle_set_, now);
  if (r.array_rejected && bad_arrays_logged_++ % 50 == 0) {
    spdlog::warn("obstacles: array ignored: {} ({} so far)", obstacles_in_.last_error(), obstacles_in_.rejected_arrays());
  }
  for (std::size_t i = 0; i < obstacles_in_.body_count(); ++i) {
    const std::uint64_t bit = std::uint64_t{1} << i;
    const mocap::ObstacleBody& b = obstacles_in_.body(i);
    const dds::ObstacleBodyConfig& c = obstacles_in_.body_config(i);
    if ((r.bodies.dropped & bit) != 0) {
      spdlog::warn("obstacles: body {} ({}) dropped: no pose for {:.0f} ms (dds.obstacles.body_timeout_ms {})", c.shape.id,
                   c.topic, static_cast<double>(now - b.last_pose_ns()) * 1e-6, obstacles_in_.config().body_timeout_ms);
    }
    if ((r.bodies.appeared & bit) != 0) {
      const Vec3& p = b.obstacle().pos_W_m;
      spdlog::info("obstacles: body {} ({}) {} at ({:.2f}, {:.2f}, {:.2f}) m", c.shape.id, c.topic,
                   b.appearances() == 1 ? "receiving" : "back", p[0], p[1], p[2]);
    }
    const std::uint64_t rejected = b.rejected();
    if (rejected > body_rejects_logged_[i] && now - body_reject_log_ns_[i] >= 1'000'000'000LL) {
      const mocap::MocapCounters& k = b.counters();
      spdlog::warn("obstacles: body {} ({}): {} samples rejected ({} in total: nan {}, jump {}, stale {}, "
                   "out_of_order {}, future {})",
                   c.shape.id, c.topic, rejected - body_rejects_logged_[i], rejected, k.rejected_nan.load(),
                   k.rejected_jump.load(), k.rejected_stale.load(), k.rejected_out_of_order.load(),
                   k.rejected_future.load());
      body_rejects_logged_[i] = rejected;
      body_reject_log_ns_[i] = now;
    }
  }
  // As merged: one obstacle form from DDS to the guidance's edge.
  if (r.changed) obstacles_.write(obstacle_set_);
}

void CommandIo::log_obstacle_summary() const {
  const dds::ObstacleInputConfig& oc = obstacles_in_.config();
  if (oc.reads_array()) {
    spdlog::info("obstacles: {} arrays accepted, {} rejected", obstacles_in_.accepted_arrays(),
                 obstacles_in_.rejected_arrays());
  }
  for (std::size_t i = 0; i < obstacles_in_.body_count(); ++i) {
    const mocap::ObstacleBody& b = obstacles_in_.body(i);
    const mocap::MocapCounters& k = b.counters();
    spdlog::info("obstacles: body {} ({}): {} poses received, {} accepted, {} rejected, appeared {}, dropped {} time(s)",
                 obstacles_in_.body_config(i).shape.id, obstacles_in_.body_config(i).topic, k.received.load(),
                 k.accepted.load(), b.rejected(), b.appearances(), b.drops());
  }
}

void CommandIo::loop() {
  while (!stop_.load()) {
    if (shutdown_.load() && !ov_.shutdown) {
      ov_.shutdown = true;
      override_.write(ov_);
      can_wake_.signal();
    }
    command::CommandRequest req;
    const auto log_rejections = [this] {  // validation and replay-guard refusals, acked by poll()
      if (commands_in_.rejected() == rejections_logged_) return;
      const command::CommandAck& r = commands_in_.last_rejection();
      spdlog::warn("{} command(s) rejected on arrival; last: id {} from client {:016x}: {}",
                   commands_in_.rejected() - rejections_logged_, r.request_id, r.client_id, r.reason.view());
      rejections_logged_ = commands_in_.rejected();
    };
    while (commands_in_.poll(req)) {
      log_rejections();
      spdlog::info("command {} (id {}){}", command::to_string(req.kind), req.request_id, req.fleet ? " (fleet)" : "");
      if (const std::string why = fleet_refusal(req); !why.empty()) {
        commands_in_.ack(req, false, why);
        spdlog::warn("command {} (id {}) {}", command::to_string(req.kind), req.request_id, why);
        continue;
      }
      if (req.kind == command::CommandKind::Kill) {
        ov_.kill = true;
        override_.write(ov_);
        can_wake_.signal();  // stop frames go out now, not at the next mocap sample
      }
      if (req.kind == command::CommandKind::StartTrajectory && req.trajectory.view() != mission_name_) {
        // One mission per daemon (config `mission:`): a different name is a mistake, not a request.
        const std::string why = "rejected: unknown trajectory '" + std::string(req.trajectory.view()) +
                                "': this daemon flies '" + mission_name_ + "' (config mission:)";
        commands_in_.ack(req, false, why);
        spdlog::warn("command {} (id {}) {}", command::to_string(req.kind), req.request_id, why);
        continue;
      }
      if (!commands_.try_push(req)) {
        commands_in_.ack(req, false, "rejected: command queue full");
        spdlog::warn("command {} (id {}) rejected: command queue full", command::to_string(req.kind), req.request_id);
      }
    }
    log_rejections();
    while (CommandAnswer* a = answers_.front()) {
      command::CommandRequest r;
      r.request_id = a->request_id;
      r.client_id = a->client_id;
      r.raw_kind = a->raw_kind;
      commands_in_.ack(r, a->accepted, a->reason);
      if (a->accepted) {
        spdlog::info("command id {} accepted: {}", a->request_id, a->reason);
      } else {
        spdlog::warn("command id {} {}", a->request_id, a->reason);
      }
      if (a->accepted && a->raw_kind == static_cast<std::uint8_t>(command::CommandKind::Disarm) && ov_.kill) {
        ov_.kill = false;  // KILLED -> DISARMED: the operator reset the kill
        override_.write(ov_);
      }
      answers_.pop();
    }
    poll_obstacles();
    poll_fleet();
    // At most 100 ms, and no later than the next live body's expiry (its drop is on time).
    std::int64_t wait_ns = 100'000'000;
    const std::int64_t expiry = obstacles_in_.next_expiry_ns();
    if (expiry != std::numeric_limits<std::int64_t>::max()) {
      wait_ns = std::clamp(expiry - mono_now_ns() + 1'000'000, std::int64_t{1'000'000}, wait_ns);
    }
    eprosima::fastdds::dds::ConditionSeq active;
    waitset_.wait(active, eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(wait_ns)));
    wake_.set_trigger_value(false);
  }
}

}  // namespace lfc::lfcd
