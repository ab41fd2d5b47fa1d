#pragma once
// Commands in, acknowledgements out: rt/lfc/command (lfc_msgs/msg/Command) and
// rt/lfc/command_ack (lfc_msgs/msg/CommandAck), both QoS class Command (reliable, volatile).
//
// poll() takes the next Command and validates it (CommandValidator: unknown kind, NaN, out of
// range). An invalid one is answered at once with accepted=false and the reason, and skipped;
// a valid one is returned for the daemon's state machine, which must answer it with ack().
//
// Not RT-safe (DDS writes); run it from the daemon's non-RT command thread, waiting on
// condition() in a WaitSet or polling. Construction throws DdsError. Not copyable.

#include "lfc/dds/command_validator.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/dds/entities.hpp"

#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"

#include <cstdint>
#include <string_view>

namespace lfc::dds {

class CommandSubscriber {
 public:
  CommandSubscriber(Participant& p, const TopicNames& topics, const CommandLimits& limits);
  /// Takes queued commands until a valid one is found (true, in `out`) or none is left (false).
  bool poll(CommandRequest& out);
  /// Answers a command returned by poll().
  bool ack(const CommandRequest& c, bool accepted, std::string_view reason);
  /// Data-available condition of the command reader, for the caller's WaitSet.
  [[nodiscard]] fdds::StatusCondition& condition() noexcept;
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }

 private:
  CommandValidator validator_;
  Reader<lfc_msgs::msg::CommandPubSubType> reader_;
  Writer<lfc_msgs::msg::CommandAckPubSubType> ack_writer_;
  lfc_msgs::msg::Command sample_;
  lfc_msgs::msg::CommandAck ack_;
  fdds::SampleInfo info_;
  std::uint64_t received_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace lfc::dds
