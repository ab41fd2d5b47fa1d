#pragma once
// Obstacle input: lfc_msgs/msg/ObstacleArray on rt/lfc/obstacles, plus optional obstacle rigid
// bodies tracked by the mocap as geometry_msgs/msg/PoseStamped (one topic per body), whose size
// and detection zone come from the configuration. Both merge into one ObstacleSet.
//
//   dds:
//     obstacles:
//       max_age_ms: 500                 # a body pose older than this drops the body
//       bodies:
//         - { topic: rt/vrpn_mocap/pole1/pose, id: 101, shape: cylinder, radius_m: 0.35,
//             height_m: 2.0, detection_radius_m: 0.75, zone_gain_mps: [0.5, 0.5, 0],
//             zone_extent_m: [0.75, 0.75, 1.0] }
//
// Body velocities come from a mocap::VelocityKf per body (capture stamps mapped as for the vehicle).
// Not RT-safe (DDS takes of unbounded sequences): run poll() from a non-RT thread and hand the
// ObstacleSet (trivially copyable) to the reference generator through a latest-value buffer.
// Construction throws DdsError / ConfigError. Not copyable.

#include "lfc/common/config.hpp"
#include "lfc/dds/entities.hpp"
#include "lfc/mocap/filter.hpp"
#include "lfc/dds/types.hpp"

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lfc_msgs/msg/ObstacleArrayPubSubTypes.h"

#include <memory>
#include <string>
#include <vector>

namespace lfc::dds {

struct ObstacleBodyConfig {
  std::string topic;
  Obstacle shape;  // id, shape, radius_m, height_m, detection_radius_m, zone_* (pos/vel unused)
};

struct ObstacleInputConfig {
  double max_age_ms = 500.0;
  std::vector<ObstacleBodyConfig> bodies;
};

/// Reads a `dds.obstacles` section.
ObstacleInputConfig obstacle_input_config_from_section(const lfc::config::Section& s);

class ObstacleInput {
 public:
  ObstacleInput(Participant& p, const std::string& array_topic, const ObstacleInputConfig& cfg,
                const mocap::MocapConfig& body_filter);
  ~ObstacleInput();
  ObstacleInput(const ObstacleInput&) = delete;
  ObstacleInput& operator=(const ObstacleInput&) = delete;
  ObstacleInput(ObstacleInput&&) = delete;
  ObstacleInput& operator=(ObstacleInput&&) = delete;

  /// Takes whatever arrived; fills `out` with the newest array's obstacles followed by every
  /// fresh body. Returns true when anything new arrived. A malformed array is dropped (the
  /// previous one stays) and its reason is kept in last_error().
  bool poll(ObstacleSet& out, std::int64_t now_mono_ns);
  [[nodiscard]] const char* last_error() const noexcept { return last_error_; }
  [[nodiscard]] std::uint64_t rejected_arrays() const noexcept { return rejected_arrays_; }
  /// Writers matched by the array reader, and by the reader of body `i` (in configuration
  /// order). A best-effort sample that arrives before its reader has matched the writer is
  /// dropped, whatever the writer reports.
  [[nodiscard]] int matched_array_writers() const noexcept;
  [[nodiscard]] int matched_body_writers(std::size_t i) const noexcept;

 private:
  struct Body;
  ObstacleInputConfig cfg_;
  Reader<lfc_msgs::msg::ObstacleArrayPubSubType> array_reader_;
  std::vector<std::unique_ptr<Body>> bodies_;
  lfc_msgs::msg::ObstacleArray array_msg_;
  ObstacleSet array_set_;
  const char* last_error_ = nullptr;
  std::uint64_t rejected_arrays_ = 0;
};

}  // namespace lfc::dds
