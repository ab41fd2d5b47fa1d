#pragma once
// Liveness trackers fed by received transfers. Fixed tables, RT-safe, no heap, no clock of
// their own: every call takes `now_ns` (lfc::mono_now_ns()).
//
//  NodeTracker      : every node's last uavcan.protocol.NodeStatus; offline after 3000 ms.
//  EscStatusTracker : the last uavcan.equipment.esc.Status per esc_index (0..31); an ESC is
//                     offline after 1200 ms without a Status (PX4's rule).

#include <array>
#include <cstddef>
#include <cstdint>

#include "lfc/can/dronecan/messages.hpp"

namespace lfc::dronecan {

class NodeTracker {
 public:
  static constexpr std::int64_t kOfflineAfter_ns = 3'000'000'000;

  struct Entry {
    bool seen = false;
    NodeStatus status{};
    std::int64_t last_ns = 0;
  };

  /// Records a NodeStatus from node `src` (1..127; other IDs are ignored). RT-safe.
  void update(std::uint8_t src, const NodeStatus& status, std::int64_t now_ns) noexcept;
  /// True when `src` sent a NodeStatus within the last 3 s. RT-safe.
  [[nodiscard]] bool online(std::uint8_t src, std::int64_t now_ns) const noexcept;
  /// Number of nodes online now. RT-safe.
  [[nodiscard]] std::size_t online_count(std::int64_t now_ns) const noexcept;
  /// The last record of `src` (seen == false if never heard or src out of range). RT-safe.
  [[nodiscard]] const Entry& entry(std::uint8_t src) const noexcept;

 private:
  std::array<Entry, 128> nodes_{};
};

class EscStatusTracker {
 public:
  static constexpr std::int64_t kOfflineAfter_ns = 1'200'000'000;
  static constexpr std::size_t kMaxEscs = 32;

  struct Entry {
    bool seen = false;
    EscStatus status{};
    std::uint8_t src = 0;     ///< node that sent it
    std::int64_t last_ns = 0;
  };

  /// Records a Status (by its esc_index). RT-safe.
  void update(std::uint8_t src, const EscStatus& status, std::int64_t now_ns) noexcept;
  /// True when ESC `index` reported within the last 1200 ms. RT-safe.
  [[nodiscard]] bool online(std::size_t index, std::int64_t now_ns) const noexcept;
  /// True when ESCs 0..count-1 are all online. RT-safe.
  [[nodiscard]] bool all_online(std::size_t count, std::int64_t now_ns) const noexcept;
  [[nodiscard]] const Entry& entry(std::size_t index) const noexcept;

 private:
  std::array<Entry, kMaxEscs> escs_{};
};

}  // namespace lfc::dronecan
