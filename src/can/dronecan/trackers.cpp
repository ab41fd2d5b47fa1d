#include "lfc/can/dronecan/trackers.hpp"

namespace lfc::dronecan {
namespace {
const NodeTracker::Entry kNoNode{};
const EscStatusTracker::Entry kNoEsc{};
}  // namespace

void NodeTracker::update(std::uint8_t src, const NodeStatus& status, std::int64_t now_ns) noexcept {
  if (src == 0 || src > kMaxNodeId) return;
  nodes_[src] = Entry{true, status, now_ns};
}

bool NodeTracker::online(std::uint8_t src, std::int64_t now_ns) const noexcept {
  const Entry& e = entry(src);
  return e.seen && now_ns - e.last_ns <= kOfflineAfter_ns;
}

std::size_t NodeTracker::online_count(std::int64_t now_ns) const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    if (online(static_cast<std::uint8_t>(i), now_ns)) ++n;
  }
  return n;
}

const NodeTracker::Entry& NodeTracker::entry(std::uint8_t src) const noexcept {
  return src == 0 || src > kMaxNodeId ? kNoNode : nodes_[src];
}

void EscStatusTracker::update(std::uint8_t src, const EscStatus& status, std::int64_t now_ns) noexcept {
  if (status.esc_index >= kMaxEscs) return;
  escs_[status.esc_index] = Entry{true, status, src, now_ns};
}

bool EscStatusTracker::online(std::size_t index, std::int64_t now_ns) const noexcept {
  const Entry& e = entry(index);
  return e.seen && now_ns - e.last_ns <= kOfflineAfter_ns;
}

bool EscStatusTracker::all_online(std::size_t count, std::int64_t now_ns) const noexcept {
  if (count > kMaxEscs) return false;
  for (std::size_t i = 0; i < count; ++i) {
    if (!online(i, now_ns)) return false;
  }
  return true;
}

const EscStatusTracker::Entry& EscStatusTracker::entry(std::size_t index) const noexcept {
  return index >= kMaxEscs ? kNoEsc : escs_[index];
}

}  // namespace lfc::dronecan
