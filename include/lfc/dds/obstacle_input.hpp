#pragma once
// Obstacle input: lfc_msgs/msg/ObstacleArray on rt/lfc/obstacles, and/or obstacle rigid bodies
// tracked by the mocap as geometry_msgs/msg/PoseStamped (one topic per body), whose size and
// detection zone come from the configuration. Both merge into one ObstacleSet
// (lfc::mocap::ObstacleMerge: the stale-body rule and the merge are there, tested without DDS).
//
//   dds:
//     obstacles:
//       source: both                    # array | bodies | both (what is read)
//       body_timeout_ms: 500            # a body without a pose for this long is dropped
//       bodies:
//         - { topic: rt/vrpn_mocap/pole1/pose, id: 101, shape: cylinder, radius_m: 0.35,
//             height_m: 2.0, detection_radius_m: 0.75, zone_gain_mps: [0.5, 0.5, 0],
//             zone_extent_m: [0.75, 0.75, 1.0] }
//
// lfc-sim reads the same section as what it publishes (source) and where (bodies[].topic).
// Body velocities come from a mocap::MocapProcessor per body, configured as the vehicle's
// (dds.mocap): same checks, stamp mapping, Kalman filter and latency compensation.
// Not RT-safe (DDS takes of unbounded sequences): lfcd runs poll() on its non-RT command thread
// and hands the ObstacleSet (trivially copyable) to the reference generator through a
// latest-value buffer. poll() does not allocate, lock (beyond Fast DDS's take) or throw.
// Construction throws DdsError / std::invalid_argument. Not copyable.

#include "lfc/common/config.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/dds/types.hpp"
#include "lfc/mocap/filter.hpp"
#include "lfc/mocap/obstacle_bodies.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include <memory>
#include <string>
#include <vector>

namespace lfc::dds {

/// What lfcd reads (and lfc-sim publishes): the ObstacleArray, the mocap bodies, or both.
enum class ObstacleSource : std::uint8_t { Array, Bodies, Both };
[[nodiscard]] const char* to_string(ObstacleSource s) noexcept;  // "array", "bodies", "both"
/// "array" | "bodies" | "both" -> source; false when unknown.
[[nodiscard]] bool obstacle_source_from_string(const std::string& s, ObstacleSource& out) noexcept;

struct ObstacleBodyConfig {
  std::string topic;
  Obstacle shape;  // id, shape, radius_m, height_m, detection_radius_m, zone_* (pos/vel unused)
};

struct ObstacleInputConfig {
  ObstacleSource source = ObstacleSource::Both;
  double body_timeout_ms = 500.0;
  std::vector<ObstacleBodyConfig> bodies;

  [[nodiscard]] bool reads_array() const noexcept { return source != ObstacleSource::Bodies; }
  [[nodiscard]] bool reads_bodies() const noexcept { return source != ObstacleSource::Array && !bodies.empty(); }
};

/// Reads a `dds.obstacles` section (finish() is the caller's). Throws ConfigError at the key's
/// line: an unknown source, source bodies without bodies, a bad body (topic not rt/..., shape,
/// radii, zone), two bodies with one id or one topic, more than 32 bodies, body_timeout_ms out of
/// [10, 10000] ms. `vehicle_topic`: the vehicle's own pose topic, which no body may use.
ObstacleInputConfig obstacle_input_config_from_section(const lfc::config::Section& s,
                                                       const std::string& vehicle_topic = "");

class ObstacleInput {
 public:
  /// The array reader exists when cfg.reads_array() (on `p`), one pose reader per body when
  /// cfg.reads_bodies() (on `mocap_p`, the participant the vehicle's own pose comes through:
  /// `p` itself, or the unauthenticated one of dds.security.mocap open).
  ObstacleInput(Participant& p, Participant& mocap_p, const std::string& array_topic, const ObstacleInputConfig& cfg,
                const mocap::MocapConfig& body_filter);
  /// Everything on `p`.
  ObstacleInput(Participant& p, const std::string& array_topic, const ObstacleInputConfig& cfg,
                const mocap::MocapConfig& body_filter)
      : ObstacleInput(p, p, array_topic, cfg, body_filter) {}
  ~ObstacleInput();
  ObstacleInput(const ObstacleInput&) = delete;
  ObstacleInput& operator=(const ObstacleInput&) = delete;
  ObstacleInput(ObstacleInput&&) = delete;
  ObstacleInput& operator=(ObstacleInput&&) = delete;

  /// Attaches every reader's data-available condition to `ws` (detach() before `ws` goes).
  void attach(fdds::WaitSet& ws);
  void detach(fdds::WaitSet& ws);

  struct PollResult {
    bool changed = false;       ///< the merged set differs: new array, accepted pose, appeared or dropped body
    bool array_rejected = false;  ///< an array was refused (reason in last_error())
    mocap::ObstacleMerge::Changes bodies;  ///< bit i: body i appeared / was dropped
  };
  /// Takes whatever arrived (receipt stamped with the clocks as read now), applies the
  /// stale-body rule at now_mono_ns and fills `out` with the merged set (the newest array's
  /// obstacles, then every live body). A malformed array is dropped (the previous one stays) and
  /// its reason kept in last_error().
  PollResult poll(ObstacleSet& out, std::int64_t now_mono_ns) noexcept;
  /// Until when poll() may wait for data before a live body has to be dropped (max() when no
  /// body is live).
  [[nodiscard]] std::int64_t next_expiry_ns() const noexcept { return merge_.next_expiry_ns(); }

  [[nodiscard]] const ObstacleInputConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const mocap::ObstacleMerge& merge() const noexcept { return merge_; }
  /// Body i in configuration order (only when config().reads_bodies()).
  [[nodiscard]] std::size_t body_count() const noexcept { return merge_.body_count(); }
  [[nodiscard]] const mocap::ObstacleBody& body(std::size_t i) const noexcept { return merge_.body(i); }
  [[nodiscard]] const ObstacleBodyConfig& body_config(std::size_t i) const noexcept { return cfg_.bodies[i]; }

  [[nodiscard]] const char* last_error() const noexcept { return last_error_; }
  [[nodiscard]] std::uint64_t accepted_arrays() const noexcept { return accepted_arrays_; }
  [[nodiscard]] std::uint64_t rejected_arrays() const noexcept { return rejected_arrays_; }
  /// Writers matched by the array reader (0 without one), and by the reader of body `i` (in
  /// configuration order). A best-effort sample that arrives before its reader has matched the
  /// writer is dropped, whatever the writer reports.
  [[nodiscard]] int matched_array_writers() const noexcept;
  [[nodiscard]] int matched_body_writers(std::size_t i) const noexcept;

 private:
  struct BodyReader;
  ObstacleInputConfig cfg_;
  std::unique_ptr<Reader<lfc_msgs::msg::ObstacleArrayPubSubType>> array_reader_;
  std::vector<std::unique_ptr<BodyReader>> body_readers_;
  mocap::ObstacleMerge merge_;
  lfc_msgs::msg::ObstacleArray array_msg_;
  ObstacleSet scratch_{};
  const char* last_error_ = nullptr;
  std::uint64_t accepted_arrays_ = 0;
  std::uint64_t rejected_arrays_ = 0;
};

}  // namespace lfc::dds
