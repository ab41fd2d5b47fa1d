#pragma once
// lfc::lfcd fleet: what a decentralized lfcd knows of the other vehicles of its fleet
// (docs/guidance.md "A fleet", docs/dds.md "A fleet on DDS"). Pure: no DDS, no thread, no clock.
//
//   FleetConfig     config/lfcd.yaml `fleet:` (this vehicle's name and the neighbour rules) plus
//                   the roster from the mission's `fleet:` section (every vehicle's name, offset,
//                   body radius and the graph): the same scenario file lfc-scenario flies offline.
//                   An empty name: no fleet, lfcd is the single vehicle it always was.
//   NeighbourTable  the command thread's side (not RT, but RT-safe: fixed arrays sized by
//                   kMaxFleet): each neighbour odometry sample is checked (finite, not from the
//                   future, newer than the last) and its arrival rate measured; the accepted
//                   samples make the FleetView handed to the reference generator (LatestValue).
//   judge_fleet     the reference generator's side (RT-safe): at its own clock reading, each
//                   neighbour is fresh (age <= stale_ms and rate >= min_rate_hz: a consensus
//                   neighbour if the graph says so, and an obstacle at its position extrapolated by
//                   its velocity over the age) or stale (kept as an obstacle at its last position
//                   and velocity, its radius grown by stale_growth_mps per second of age, at most
//                   stale_max_growth_m; never a consensus neighbour). A neighbour never heard has
//                   no position to avoid: it is counted, and lfcd refuses to arm until every
//                   member has been heard (command_io).
//
// The clocks: an odometry stamp is the sender's CLOCK_REALTIME of the pose (docs/dds.md), mapped
// to this host's CLOCK_MONOTONIC on receipt; the age is therefore only right with the hosts'
// clocks synchronized (chrony or PTP in a lab, within a few ms). A sender whose clock runs ahead
// by more than max_future_ms has its samples rejected (counted); one running behind looks old,
// hence stale: both fail towards keeping the other vehicle as a grown obstacle.

#include "lfc/common/config.hpp"
#include "lfc/common/eigen_edge.hpp"
#include "lfc/common/values.hpp"
#include "lfc/common/vehicle_name.hpp"
#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/mocap/filter.hpp"
#include "lfc/scenario/scenario.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lfc::lfcd {

inline constexpr std::size_t kMaxFleet = 16;               ///< vehicles in one fleet, this one included
inline constexpr std::size_t kMaxNeighbours = kMaxFleet - 1;

struct FleetMemberConfig {
  std::string name;
  Vec3 offset_m{};            ///< its formation offset d_j
  double body_radius_m = 0.0;  ///< centre to propeller tip (its vehicle file)
  bool neighbour = false;     ///< an edge of this vehicle's consensus graph
};

struct FleetConfig {
  std::string name;  ///< this vehicle ("" = no fleet); its topics live under rt/<name>/lfc
  std::size_t self = 0;  ///< its index in the mission's roster
  Vec3 offset_m{};       ///< d_i
  scenario::FleetGraph graph = scenario::FleetGraph::complete;
  std::vector<FleetMemberConfig> members;  ///< the others, in roster order (at most kMaxNeighbours)
  std::string command_topic = "rt/fleet/command";  ///< the fleet's shared FleetCommand topic
  double stale_ms = 300.0;          ///< odometry older than this: stale
  double min_rate_hz = 5.0;         ///< odometry slower than this (over rate_window_s): stale
  double rate_window_s = 1.0;
  double max_future_ms = 50.0;      ///< a stamp later than its receipt by more: rejected (clocks)
  double stale_growth_mps = 0.5;    ///< a stale neighbour's radius grows by this per second of age
  double stale_max_growth_m = 1.0;  ///< ... up to this much
  double max_start_delay_s = 60.0;  ///< a fleet start_time further ahead than this: rejected

  [[nodiscard]] bool enabled() const noexcept { return !name.empty(); }
  /// The member of that name, or nullopt (unknown names in a fleet command). Not RT-safe.
  [[nodiscard]] std::optional<std::size_t> member_index(std::string_view member) const noexcept;
  /// Whether `vehicle` is this vehicle or a member. Not RT-safe.
  [[nodiscard]] bool knows(std::string_view vehicle) const noexcept;

  static const std::array<config::NumberKey<FleetConfig>, 7>& number_keys();
};

/// Parses lfcd's `fleet:` section (keys: name, command_topic and the number keys above) and,
/// with a name, takes the roster from the mission's `fleet:` section: the name must be one of its
/// vehicles, and the fleet at most kMaxFleet. Throws ConfigError naming file, line, key, reason.
FleetConfig fleet_config_from_section(const config::Section& s, const scenario::Scenario& mission);

/// One neighbour's newest accepted odometry.
struct NeighbourSample {
  std::uint64_t seq = 0;       ///< accepted samples so far (0: never heard)
  std::int64_t stamp_ns = 0;   ///< the pose's instant, CLOCK_MONOTONIC of this host
  std::int64_t receive_ns = 0;
  Vec3 pos_W_m{};
  Vec3 vel_W_mps{};
  double rate_hz = 0.0;        ///< arrivals over rate_window_s, at the last arrival
};

/// What the command thread hands to the reference generator (trivially copyable).
struct FleetView {
  std::uint32_t count = 0;  ///< = members.size()
  std::array<NeighbourSample, kMaxNeighbours> items{};
};

enum class NeighbourVerdict : std::uint8_t { accepted, nonfinite, future, out_of_order, unknown_member };
const char* to_string(NeighbourVerdict v) noexcept;

struct NeighbourCounters {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t nonfinite = 0;
  std::uint64_t future = 0;
  std::uint64_t out_of_order = 0;
};

class NeighbourTable {
 public:
  /// Sizes everything for config.members (at most kMaxNeighbours). Not RT-safe (allocates).
  explicit NeighbourTable(const FleetConfig& config);

  /// One odometry sample of member `index`: stamp (this host's CLOCK_MONOTONIC), position and
  /// velocity in W, received at receive_ns. RT-safe (no allocation, no exception).
  NeighbourVerdict offer(std::size_t index, std::int64_t stamp_ns, const Vec3& pos_W_m, const Vec3& vel_W_mps,
                         std::int64_t receive_ns) noexcept;
  [[nodiscard]] const FleetView& view() const noexcept { return view_; }
  [[nodiscard]] const NeighbourCounters& counters(std::size_t index) const noexcept { return counters_[index]; }
  [[nodiscard]] std::size_t size() const noexcept { return view_.count; }
  /// Members never heard (no accepted sample yet), in roster order, as a bit set.
  [[nodiscard]] std::uint32_t never_heard() const noexcept;

 private:
  const FleetConfig& cfg_;
  FleetView view_{};
  std::array<NeighbourCounters, kMaxNeighbours> counters_{};
  std::vector<mocap::RateMonitor> rates_;
};

/// How the reference generator sees the fleet at one instant.
struct FleetJudgement {
  std::size_t members = 0;      ///< written to `out` (fresh + stale)
  std::size_t fresh = 0;
  std::size_t stale = 0;
  std::size_t never_heard = 0;  ///< not written: no position known
  std::uint32_t stale_mask = 0;  ///< bit j: member j stale
};

/// The members of `view` as guidance::FleetMember (at most out.size()) at now_ns; a member of
/// cfg beyond view.count, or never heard in it, is counted in never_heard. RT-safe.
FleetJudgement judge_fleet(const FleetConfig& cfg, const FleetView& view, std::int64_t now_ns,
                           std::span<guidance::FleetMember> out) noexcept;

/// Whether a fleet start_trajectory's start_time (CLOCK_REALTIME, ns) is acceptable at
/// now_realtime_ns: not zero, not more than past_window_ms ago, not more than max_start_delay_s
/// ahead. False with the reason in `reason`. Not RT-safe (formats text; the command thread's).
bool check_fleet_start(std::int64_t start_realtime_ns, std::int64_t now_realtime_ns, double past_window_ms,
                       double max_start_delay_s, std::string& reason);

}  // namespace lfc::lfcd
