#include "lfc/lfcd/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lfc::lfcd {

namespace {
using config::Range;
using config::Section;

bool finite3(const Vec3& v) noexcept { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

const std::array<config::NumberKey<FleetConfig>, 7>& FleetConfig::number_keys() {
  static const std::array<config::NumberKey<FleetConfig>, 7> keys{{
      {"stale_ms", &FleetConfig::stale_ms, Range{10, 10000}},
      {"min_rate_hz", &FleetConfig::min_rate_hz, Range{0.1, 1000}},
      {"rate_window_s", &FleetConfig::rate_window_s, Range{0.1, 10}},
      {"max_future_ms", &FleetConfig::max_future_ms, Range{0, 10000}},
      {"stale_growth_mps", &FleetConfig::stale_growth_mps, Range{0, 10}},
      {"stale_max_growth_m", &FleetConfig::stale_max_growth_m, Range{0, 10}},
      {"max_start_delay_s", &FleetConfig::max_start_delay_s, Range{0, 3600}},
  }};
  return keys;
}

std::optional<std::size_t> FleetConfig::member_index(std::string_view member) const noexcept {
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (members[i].name == member) return i;
  }
  return std::nullopt;
}

bool FleetConfig::knows(std::string_view vehicle) const noexcept {
  return vehicle == name || member_index(vehicle).has_value();
}

FleetConfig fleet_config_from_section(const Section& s, const scenario::Scenario& mission) {
  FleetConfig c;
  c.name = s.text("name", "");
  c.command_topic = s.text("command_topic", c.command_topic);
  if (c.command_topic.rfind("rt/", 0) != 0) throw s.error("command_topic", "must start with rt/ (ROS 2 topic mapping)");
  config::read_numbers(s, c, FleetConfig::number_keys());
  if (c.rate_window_s * c.min_rate_hz < 2.0) {
    throw s.error("min_rate_hz", "times rate_window_s must be at least 2 (two arrivals make a rate)");
  }
  s.finish();
  if (c.name.empty()) return c;
  if (!valid_vehicle_name(c.name)) {
    throw s.error("name", "'" + c.name + "' is not a topic namespace: " + kVehicleNameRule);
  }
  if (!mission.fleet) {
    throw s.error("name", "a fleet vehicle needs a mission with a fleet: section (its roster); " + mission.file +
                              " has none");
  }
  const scenario::FleetSpec& f = *mission.fleet;
  if (f.vehicles.size() > kMaxFleet) {
    throw s.error("name", "the mission's fleet has " + std::to_string(f.vehicles.size()) + " vehicles; lfcd takes at most " +
                              std::to_string(kMaxFleet));
  }
  std::optional<std::size_t> self;
  for (std::size_t i = 0; i < f.vehicles.size(); ++i) {
    if (f.vehicles[i].name == c.name) self = i;
    if (!valid_vehicle_name(f.vehicles[i].name)) {
      throw s.error("name", "the mission's fleet vehicle '" + f.vehicles[i].name + "' (" + mission.file +
                                ") is not a topic namespace");
    }
  }
  if (!self) {
    std::string names;
    for (const auto& v : f.vehicles) names += (names.empty() ? "" : ", ") + v.name;
    throw s.error("name", "'" + c.name + "' is not a vehicle of the mission's fleet (" + mission.file + ": " + names + ")");
  }
  c.self = *self;
  c.graph = f.graph;
  const Eigen::Vector3d& d = f.vehicles[*self].offset_m;
  c.offset_m = {d.x(), d.y(), d.z()};
  for (std::size_t j = 0; j < f.vehicles.size(); ++j) {
    if (j == *self) continue;
    const scenario::FleetVehicle& v = f.vehicles[j];
    c.members.push_back({v.name, {v.offset_m.x(), v.offset_m.y(), v.offset_m.z()}, v.vehicle.body_radius_m,
                         f.edge(*self, j)});
  }
  return c;
}

const char* to_string(NeighbourVerdict v) noexcept {
  switch (v) {
    case NeighbourVerdict::accepted: return "accepted";
    case NeighbourVerdict::nonfinite: return "nonfinite";
    case NeighbourVerdict::future: return "future";
    case NeighbourVerdict::out_of_order: return "out_of_order";
    case NeighbourVerdict::unknown_member: return "unknown_member";
  }
  return "?";
}

NeighbourTable::NeighbourTable(const FleetConfig& config) : cfg_(config) {
  const std::size_t n = std::min(config.members.size(), kMaxNeighbours);
  view_.count = static_cast<std::uint32_t>(n);
  rates_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) rates_.emplace_back(config.min_rate_hz, 1e9, config.rate_window_s);
}

NeighbourVerdict NeighbourTable::offer(std::size_t index, std::int64_t stamp_ns, const Vec3& pos_W_m,
                                       const Vec3& vel_W_mps, std::int64_t receive_ns) noexcept {
  if (index >= view_.count) return NeighbourVerdict::unknown_member;
  NeighbourCounters& k = counters_[index];
  ++k.received;
  if (!finite3(pos_W_m) || !finite3(vel_W_mps)) {
    ++k.nonfinite;
    return NeighbourVerdict::nonfinite;
  }
  if (static_cast<double>(stamp_ns - receive_ns) > cfg_.max_future_ms * 1e6) {
    ++k.future;
    return NeighbourVerdict::future;
  }
  NeighbourSample& s = view_.items[index];
  if (s.seq > 0 && stamp_ns <= s.stamp_ns) {
    ++k.out_of_order;
    return NeighbourVerdict::out_of_order;
  }
  (void)rates_[index].record(receive_ns);
  ++k.accepted;
  s.seq++;
  s.stamp_ns = stamp_ns;
  s.receive_ns = receive_ns;
  s.pos_W_m = pos_W_m;
  s.vel_W_mps = vel_W_mps;
  s.rate_hz = rates_[index].stats(receive_ns).rate_hz;
  return NeighbourVerdict::accepted;
}

std::uint32_t NeighbourTable::never_heard() const noexcept {
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < view_.count; ++i) {
    if (view_.items[i].seq == 0) mask |= 1U << i;
  }
  return mask;
}

FleetJudgement judge_fleet(const FleetConfig& cfg, const FleetView& view, std::int64_t now_ns,
                           std::span<guidance::FleetMember> out) noexcept {
  FleetJudgement j;
  const std::size_t n = std::min<std::size_t>(cfg.members.size(), kMaxNeighbours);
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= view.count || view.items[i].seq == 0) {  // no position known yet
      ++j.never_heard;
      continue;
    }
    if (j.members >= out.size()) break;
    const NeighbourSample& s = view.items[i];
    const FleetMemberConfig& m = cfg.members[i];
    // Age of the pose itself (its stamp), at this cycle's clock; a sample taken between the
    // cycle's wake-up and now reads as age 0.
    const double age_s = std::max(0.0, static_cast<double>(now_ns - s.stamp_ns) * 1e-9);
    const bool fresh = age_s * 1e3 <= cfg.stale_ms && s.rate_hz >= cfg.min_rate_hz;
    guidance::FleetMember& f = out[j.members++];
    f.offset_m = eig(m.offset_m);
    f.vel_W_mps = eig(s.vel_W_mps);
    if (fresh) {
      ++j.fresh;
      f.pos_W_m = eig(s.pos_W_m) + eig(s.vel_W_mps) * age_s;  // where it is now, by its own velocity
      f.body_radius_m = m.body_radius_m;
      f.neighbour = m.neighbour;
    } else {
      ++j.stale;
      j.stale_mask |= 1U << i;
      // Its last position and velocity; where it may be since grows with the time unseen.
      f.pos_W_m = eig(s.pos_W_m);
      f.body_radius_m = m.body_radius_m + std::min(cfg.stale_max_growth_m, cfg.stale_growth_mps * age_s);
      f.neighbour = false;
    }
  }
  return j;
}

bool check_fleet_start(std::int64_t start_realtime_ns, std::int64_t now_realtime_ns, double past_window_ms,
                       double max_start_delay_s, std::string& reason) {
  char buf[160];
  if (start_realtime_ns == 0) {
    reason = "a fleet start_trajectory needs start_time (the leader's t = 0, CLOCK_REALTIME)";
    return false;
  }
  const double ahead_s = static_cast<double>(start_realtime_ns - now_realtime_ns) * 1e-9;
  if (ahead_s < -past_window_ms * 1e-3) {
    std::snprintf(buf, sizeof buf, "start_time %.3f s in the past (more than %.0f ms)", -ahead_s, past_window_ms);
    reason = buf;
    return false;
  }
  if (ahead_s > max_start_delay_s) {
    std::snprintf(buf, sizeof buf, "start_time %.3f s ahead, beyond fleet.max_start_delay_s %.0f", ahead_s,
                  max_start_delay_s);
    reason = buf;
    return false;
  }
  return true;
}

}  // namespace lfc::lfcd
