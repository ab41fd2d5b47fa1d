#pragma once
// Commands in, acknowledgements out: rt/lfc/command (lfc_msgs/msg/Command) and
// rt/lfc/command_ack (lfc_msgs/msg/CommandAck), both QoS class Command (reliable, volatile).
//
// poll() takes the next Command and validates it (command::CommandValidator: unknown kind, NaN, out of
// range). An invalid one is answered at once with accepted=false and the reason, and skipped;
// a valid one is returned for the daemon's state machine, which must answer it with ack().
//
// Duplicates: senders may repeat a command until they see its ack (a reliable writer can lose
// a sample written while the reader is still discovering it). A repeat of (sender, request_id)
// among the last 64 commands is not passed on again: its ack is re-sent if there is one.
//
// Replays (lfc/command/replay_guard.hpp): any other command passes the command::ReplayGuard first (client_id,
// request_id above that client's last, stamp within dds.commands.stamp_window_ms of this
// computer's CLOCK_REALTIME); a refused one is answered with accepted=false and the guard's
// reason, and counted in replays_refused().
//
// Not RT-safe (DDS writes); run it from the daemon's non-RT command thread, waiting on
// condition() in a WaitSet or polling. Construction throws DdsError. Not copyable.

#include "lfc/command/validator.hpp"
#include "lfc/dds/config.hpp"
#include "lfc/dds/entities.hpp"

#include "lfc_msgs/msg/CommandAckPubSubTypes.h"
#include "lfc_msgs/msg/CommandPubSubTypes.h"
#include "lfc_msgs/msg/FleetCommandPubSubTypes.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lfc::dds {

/// A fleet vehicle's part in the fleet's shared command topic (lfc_msgs/FleetCommand).
struct FleetCommandAddress {
  std::string topic;                ///< e.g. rt/fleet/command
  std::string self;                 ///< this vehicle's name
  std::vector<std::string> roster;  ///< every vehicle of the fleet, this one included
};

class CommandSubscriber {
 public:
  /// `fleet`: also read the fleet's FleetCommands addressed to this vehicle (null: none). A fleet
  /// command that names a vehicle outside the roster is refused (acked, counted) by every vehicle;
  /// one that names others only is left (counted in fleet_not_addressed()).
  CommandSubscriber(Participant& p, const TopicNames& topics, const command::CommandLimits& limits,
                    const FleetCommandAddress* fleet = nullptr);
  /// Takes queued commands until a valid one is found (true, in `out`) or none is left (false).
  bool poll(command::CommandRequest& out);
  /// Answers a command returned by poll().
  bool ack(const command::CommandRequest& c, bool accepted, std::string_view reason);
  /// Data-available condition of the command reader, for the caller's WaitSet.
  [[nodiscard]] fdds::StatusCondition& condition() noexcept;
  /// Data-available condition of the fleet command reader (null without a fleet).
  [[nodiscard]] fdds::StatusCondition* fleet_condition() noexcept;
  [[nodiscard]] std::uint64_t fleet_received() const noexcept { return fleet_received_; }
  [[nodiscard]] std::uint64_t fleet_not_addressed() const noexcept { return fleet_not_addressed_; }
  [[nodiscard]] std::uint64_t fleet_malformed() const noexcept { return fleet_malformed_; }
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  /// The limits every command is validated against.
  [[nodiscard]] const command::CommandLimits& limits() const noexcept { return validator_.limits(); }
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }
  /// The last command poll() rejected itself (validation or replay guard) with its reason, for
  /// the caller's log: the ack carries the same reason.
  [[nodiscard]] const command::CommandAck& last_rejection() const noexcept { return last_rejection_; }
  [[nodiscard]] std::uint64_t duplicates() const noexcept { return duplicates_; }
  [[nodiscard]] std::uint64_t replays_refused() const noexcept { return replays_refused_; }
  /// Command writers this subscriber's reader has matched, and ack readers its ack writer has
  /// matched. Matching is one-sided: an ack written before the writer has matched a client's
  /// (volatile) ack reader never reaches that client, whatever the client's own reader reports.
  [[nodiscard]] int matched_command_writers() const noexcept { return reader_.status().matched.load(); }
  [[nodiscard]] int matched_ack_readers() const noexcept { return ack_writer_.status().matched.load(); }

 private:
  command::CommandValidator validator_;
  command::ReplayGuard replay_guard_;
  Reader<lfc_msgs::msg::CommandPubSubType> reader_;
  Writer<lfc_msgs::msg::CommandAckPubSubType> ack_writer_;
  lfc_msgs::msg::Command sample_;
  lfc_msgs::msg::CommandAck ack_;
  fdds::SampleInfo info_;
  std::uint64_t received_ = 0;
  std::uint64_t rejected_ = 0;
  command::CommandAck last_rejection_;
  std::uint64_t duplicates_ = 0;
  std::uint64_t replays_refused_ = 0;
  std::unique_ptr<FleetCommandAddress> fleet_;
  std::unique_ptr<Reader<lfc_msgs::msg::FleetCommandPubSubType>> fleet_reader_;
  lfc_msgs::msg::FleetCommand fleet_sample_;
  std::uint64_t fleet_received_ = 0;
  std::uint64_t fleet_not_addressed_ = 0;
  std::uint64_t fleet_malformed_ = 0;

  struct Seen {
    fdds::InstanceHandle_t sender;
    std::uint32_t request_id = 0;
    std::uint64_t client_id = 0;
    bool acked = false;
    command::CommandAck ack;
  };
  void reject(const command::CommandRequest& c, const FixedText<129>& reason);
  /// Dedup, replay guard and validation of one taken command (true: `c` is for the daemon).
  bool admit(command::CommandRequest& c);
  /// Unpacks one FleetCommand sample: true when it is for this vehicle and well formed (in `c`).
  bool admit_fleet(command::CommandRequest& c);
  Seen* find_seen(const fdds::InstanceHandle_t& sender, std::uint32_t request_id);
  std::array<Seen, 64> seen_{};
  std::size_t seen_next_ = 0;
};

}  // namespace lfc::dds
