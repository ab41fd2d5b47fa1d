#pragma once
// Application-level replay protection on commands, pure (no DDS, no clock of its own). DDS
// Security decides who may publish a command; this decides whether a command from an allowed
// sender is new: a recorded command sent again later, or twice, must not move the vehicle.
//
// Rule, per client (Command.client_id, non-zero): a command is admitted when its request_id is
// above the last admitted one of that client and its stamp (the sender's CLOCK_REALTIME) lies
// within `stamp_window_ms` of the receiver's clock, either way. The first command of a client
// is admitted on its stamp alone. Clients live in a fixed table of kMaxClients; a client whose
// newest admitted stamp is older than the window gives its slot to a new one (any command of
// it would be refused on its stamp anyway), and when none has, a new client is refused.
// After a restart the table is empty: a command recorded less than one window ago can be
// replayed once, which is what the window bounds.
//
// Retransmissions of one sample (the same DDS writer and request_id, while its ack is awaited)
// are CommandSubscriber's business, before this guard; they do not count as replays.
//
// admit() is RT-safe: no allocation, no lock, no exception, snprintf into a fixed buffer.
// Constructor throws std::invalid_argument on a bad config. Copyable (plain data).

#include "lfc/command/command.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace lfc::command {

struct ReplayConfig {
  bool enabled = true;            // dds.commands.replay_protection
  double stamp_window_ms = 5000;  // dds.commands.stamp_window_ms, (0, 600000]
};

class ReplayGuard {
 public:
  static constexpr std::size_t kMaxClients = 32;

  explicit ReplayGuard(const ReplayConfig& config);

  /// True when the command of `client_id` with `request_id`, stamped `stamp_ns`, is new at
  /// receiver time `now_ns` (both CLOCK_REALTIME ns); it is then recorded. Otherwise false and
  /// `reason` says why ("replayed or old request_id 7 from client 00000000000000ab (last 9)").
  bool admit(std::uint64_t client_id, std::uint32_t request_id, std::int64_t stamp_ns, std::int64_t now_ns,
             FixedText<129>& reason) noexcept;

  [[nodiscard]] const ReplayConfig& config() const noexcept { return config_; }
  /// Clients in the table (tests, statistics).
  [[nodiscard]] std::size_t clients() const noexcept;

 private:
  struct Client {
    std::uint64_t id = 0;  // 0 = free slot
    std::uint32_t last_request_id = 0;
    std::int64_t newest_stamp_ns = 0;
  };
  ReplayConfig config_;
  std::int64_t window_ns_;
  std::array<Client, kMaxClients> clients_{};
};

}  // namespace lfc::command
