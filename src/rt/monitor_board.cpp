#include "lfc/rt/monitor_board.hpp"

#include <stdexcept>

namespace lfc::rt {

std::size_t MonitorBoard::add(ThreadMonitor& monitor) {
  if (count_ == kMaxThreads)
    throw std::length_error("MonitorBoard: more than " + std::to_string(kMaxThreads) + " threads (adding '" +
                            monitor.config().name + "')");
  monitors_[count_] = &monitor;
  return count_++;
}

std::uint64_t MonitorBoard::poll() noexcept {
  for (std::size_t i = 0; i < count_; ++i) (void)monitors_[i]->check();
  return faults();
}

std::uint64_t MonitorBoard::faults() const noexcept {
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < count_; ++i)
    word |= static_cast<std::uint64_t>(monitors_[i]->faults()) << (kBitsPerThread * i);
  return word;
}

std::string MonitorBoard::describe(std::uint64_t word) const {
  std::string out;
  for (std::size_t i = 0; i < count_; ++i) {
    const auto mask = static_cast<std::uint32_t>((word >> (kBitsPerThread * i)) & 0xFFU);
    if (mask == 0) continue;
    if (!out.empty()) out += " ";
    out += monitors_[i]->config().name + ":" + fault_names(mask);
  }
  return out;
}

}  // namespace lfc::rt
