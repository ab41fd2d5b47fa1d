#include "lfc/dds/command_subscriber.hpp"

#include "lfc/common/clock.hpp"
#include "lfc/dds/conversions.hpp"

namespace lfc::dds {

CommandSubscriber::CommandSubscriber(Participant& p, const TopicNames& topics, const command::CommandLimits& limits,
                                     const FleetCommandAddress* fleet)
    : validator_(limits),
      replay_guard_(limits.replay),
      reader_(p, topics.command, QosClass::Command),
      ack_writer_(p, topics.command_ack, QosClass::Command) {
  reader_.get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  if (fleet != nullptr) {
    fleet_ = std::make_unique<FleetCommandAddress>(*fleet);
    fleet_reader_ = std::make_unique<Reader<lfc_msgs::msg::FleetCommandPubSubType>>(p, fleet->topic, QosClass::Command);
    fleet_reader_->get()->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }
}

fdds::StatusCondition& CommandSubscriber::condition() noexcept { return reader_.get()->get_statuscondition(); }

fdds::StatusCondition* CommandSubscriber::fleet_condition() noexcept {
  return fleet_reader_ ? &fleet_reader_->get()->get_statuscondition() : nullptr;
}

CommandSubscriber::Seen* CommandSubscriber::find_seen(const fdds::InstanceHandle_t& sender, std::uint32_t request_id) {
  for (auto& s : seen_) {
    if (s.request_id == request_id && s.sender == sender && s.sender.isDefined()) return &s;
  }
  return nullptr;
}

bool CommandSubscriber::admit(command::CommandRequest& c) {
  if (Seen* s = find_seen(info_.publication_handle, c.request_id)) {
    ++duplicates_;
    if (s->acked) {
      to_msg(s->ack, ack_);
      ack_writer_.write(ack_);
    }
    return false;
  }
  Seen& slot = seen_[seen_next_];
  seen_next_ = (seen_next_ + 1) % seen_.size();
  slot = Seen{info_.publication_handle, c.request_id, c.client_id, false, {}};
  FixedText<129> reason;
  if (!replay_guard_.admit(c.client_id, c.request_id, c.stamp_ns, lfc::realtime_now_ns(), reason)) {
    ++replays_refused_;
    reject(c, reason);
    return false;
  }
  if (validator_.validate(c, reason)) return true;
  reject(c, reason);
  return false;
}

bool CommandSubscriber::admit_fleet(command::CommandRequest& c) {
  ++fleet_received_;
  c = command_from_msg(fleet_sample_.command(), lfc::mono_now_ns());
  c.fleet = true;
  c.start_realtime_ns = from_time_msg(fleet_sample_.start_time());
  bool addressed = fleet_sample_.vehicles().empty();
  std::string unknown;
  for (const auto& v : fleet_sample_.vehicles()) {
    const std::string name(v.c_str());
    addressed = addressed || name == fleet_->self;
    bool known = false;
    for (const std::string& r : fleet_->roster) known = known || r == name;
    if (!known && unknown.empty()) unknown = name;
  }
  if (!unknown.empty()) {
    // Refused by everyone who reads it: a fleet command with a typo must not start part of the fleet.
    ++fleet_malformed_;
    std::string roster;
    for (const std::string& r : fleet_->roster) roster += (roster.empty() ? "" : ", ") + r;
    FixedText<129> reason;
    reason.assign("rejected: fleet command names unknown vehicle '" + unknown + "' (fleet: " + roster + ")");
    if (find_seen(info_.publication_handle, c.request_id) == nullptr) {
      Seen& slot = seen_[seen_next_];
      seen_next_ = (seen_next_ + 1) % seen_.size();
      slot = Seen{info_.publication_handle, c.request_id, c.client_id, false, {}};
      reject(c, reason);
    }
    return false;
  }
  if (!addressed) {
    ++fleet_not_addressed_;
    return false;
  }
  return true;
}

bool CommandSubscriber::poll(command::CommandRequest& out) {
  while (reader_.take(sample_, info_)) {
    ++received_;
    command::CommandRequest c = command_from_msg(sample_, lfc::mono_now_ns());
    if (admit(c)) {
      out = c;
      return true;
    }
  }
  while (fleet_reader_ && fleet_reader_->take(fleet_sample_, info_)) {
    ++received_;
    command::CommandRequest c;
    if (admit_fleet(c) && admit(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

void CommandSubscriber::reject(const command::CommandRequest& c, const FixedText<129>& reason) {
  ++rejected_;
  last_rejection_.request_id = c.request_id;
  last_rejection_.client_id = c.client_id;
  last_rejection_.raw_kind = c.raw_kind;
  last_rejection_.reason = reason;
  ack(c, false, reason.view());
}

bool CommandSubscriber::ack(const command::CommandRequest& c, bool accepted, std::string_view reason) {
  command::CommandAck a;
  a.request_id = c.request_id;
  a.client_id = c.client_id;
  a.raw_kind = c.raw_kind;
  a.accepted = accepted;
  a.reason.assign(accepted ? std::string_view() : reason);
  for (auto& s : seen_) {
    if (s.request_id == c.request_id && s.client_id == c.client_id && !s.acked) {
      s.acked = true;
      s.ack = a;
      break;
    }
  }
  to_msg(a, ack_);
  return ack_writer_.write(ack_);
}

}  // namespace lfc::dds
