#include "lfc/command/replay_guard.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lfc::command {

ReplayGuard::ReplayGuard(const ReplayConfig& config)
    : config_(config), window_ns_(static_cast<std::int64_t>(config.stamp_window_ms * 1e6)) {
  if (!(config.stamp_window_ms > 0.0 && config.stamp_window_ms <= 600000.0)) {
    throw std::invalid_argument("stamp_window_ms " + std::to_string(config.stamp_window_ms) +
                                " is outside (0, 600000]");
  }
}

std::size_t ReplayGuard::clients() const noexcept {
  std::size_t n = 0;
  for (const Client& c : clients_) n += c.id != 0 ? 1 : 0;
  return n;
}

bool ReplayGuard::admit(std::uint64_t client_id, std::uint32_t request_id, std::int64_t stamp_ns, std::int64_t now_ns,
                        FixedText<129>& reason) noexcept {
  if (!config_.enabled) return true;
  if (client_id == 0) {
    std::snprintf(reason.chars.data(), reason.chars.size(), "no client_id (a sender sets a non-zero client_id)");
    return false;
  }
  const std::int64_t age_ns = now_ns - stamp_ns;
  if (age_ns > window_ns_ || age_ns < -window_ns_) {
    std::snprintf(reason.chars.data(), reason.chars.size(),
                  "stamp %.3f s %s this vehicle's clock, outside the %g ms window (replay or unsynced clock)",
                  std::fabs(static_cast<double>(age_ns)) * 1e-9, age_ns > 0 ? "behind" : "ahead of",
                  config_.stamp_window_ms);
    return false;
  }
  Client* slot = nullptr;
  Client* free_slot = nullptr;
  Client* expired = nullptr;  // the stalest client whose every command would be refused on its stamp now
  for (Client& c : clients_) {
    if (c.id == client_id) {
      slot = &c;
      break;
    }
    if (c.id == 0) {
      if (free_slot == nullptr) free_slot = &c;
    } else if (now_ns - c.newest_stamp_ns > window_ns_ &&
               (expired == nullptr || c.newest_stamp_ns < expired->newest_stamp_ns)) {
      expired = &c;
    }
  }
  Client* const reusable = free_slot != nullptr ? free_slot : expired;
  if (slot != nullptr) {
    if (request_id <= slot->last_request_id) {
      std::snprintf(reason.chars.data(), reason.chars.size(),
                    "replayed or old request_id %" PRIu32 " from client %016" PRIx64 " (last accepted %" PRIu32 ")",
                    request_id, client_id, slot->last_request_id);
      return false;
    }
  } else {
    if (reusable == nullptr) {
      std::snprintf(reason.chars.data(), reason.chars.size(),
                    "client table full (%zu clients active within the %g ms window)", kMaxClients,
                    config_.stamp_window_ms);
      return false;
    }
    slot = reusable;
    *slot = Client{client_id, 0, stamp_ns};
  }
  slot->last_request_id = request_id;
  if (stamp_ns > slot->newest_stamp_ns) slot->newest_stamp_ns = stamp_ns;
  return true;
}

}  // namespace lfc::command
