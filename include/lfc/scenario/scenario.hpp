#pragma once
// lfc::scenario: the gain set and the scenario file of the offline runner (lfc-scenario).
//
// GainSet is the one YAML file of controller and generator gains (config/gains/<name>.yaml):
//   position: {...}  (control/position_controller.hpp)
//   attitude: {...}  (control/attitude_controller.hpp)
//   lfc:      {...}  (guidance/lfc_generator.hpp)
// The daemon loads the same file, so offline and flight run the same numbers.
//
// Scenario schema (users script these keys; unknown keys and out-of-range values are errors
// "file:line: key: reason" and the run does not start):
//   name: text                       duration_s: (0, 3600]
//   vehicle: a name in config/vehicles or a path
//   gains: a name in config/gains or a path (optional, default "default")
//   reference: a trajectory (guidance/trajectory.hpp)
//   initial: {position_m: [x, y, z]}  (optional; default the reference at t = 0)
//   obstacles: [ an obstacle (guidance/obstacle.hpp), ... ]  (optional)
//   disturbance: {force_W_N, torque_B_Nm, gust: {...}}       (optional; model/quadrotor.hpp)
//   sensing: {mocap_rate_hz, mocap_latency_ms, mocap_noise_m, mocap_jitter_ms, seed}  (optional)
//     without it the loops see the true state; with it they see what the daemon sees: poses
//     captured at mocap_rate_hz with Gaussian noise (std dev mocap_noise_m per axis), received
//     mocap_latency_ms plus a uniform [0, mocap_jitter_ms] later (in order), through the
//     daemon's own mocap chain (lfc::mocap::MocapProcessor: validation, velocity Kalman filter,
//     latency compensation; its shipped defaults). Deterministic for a given seed.
//   fleet: (optional; a run of several vehicles, FleetRunner)
//     vehicles: [{name, offset_m: [x, y, z], start_m: [x, y, z] (default: the reference at t = 0
//                 plus the offset), vehicle: (default the scenario's), stop_s: T (optional: from
//                 T on the vehicle holds where it is, its reference frozen; the others fly on)}]
//     graph: complete | ring | leader_only   (the consensus edges; every other vehicle is an
//            obstacle whatever the graph)
//   Names are unique and are the run's sub-folders; at least 1 vehicle, at most kMaxFleet.
// A scenario whose obstacle passes the leader faster than the vehicle can get out of its way is
// refused at load, with the obstacle, the speed and the limit (Scenario::unservable).
// Relative paths are tried from the working directory, then from the scenario's folder.
// Loading is start-up code: allocates, throws ConfigError.

#include "lfc/common/config.hpp"
#include "lfc/control/attitude_controller.hpp"
#include "lfc/control/position_controller.hpp"
#include "lfc/guidance/lfc_generator.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/guidance/trajectory.hpp"
#include "lfc/model/quadrotor.hpp"
#include "lfc/model/vehicle.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lfc::scenario {

struct GainSet {
  control::PositionConfig position;
  control::AttitudeConfig attitude;
  guidance::LfcConfig lfc;
  std::string file;  ///< where load() found it

  static GainSet from_section(const config::Section& s);
  /// A name in gains/ ("default", config::resolve_named_file: beside `referring_file`, then in
  /// the data folder) or a path; `referring_file` and `key` name the place that asked in errors.
  static GainSet load(const std::string& name_or_path, const std::string& referring_file = "",
                      const std::string& key = "gains");
};

/// A scenario's `sensing:` section (see above). enabled false: the loops see the true state.
struct Sensing {
  bool enabled = false;
  double mocap_rate_hz = 100.0;
  double mocap_latency_ms = 0.0;
  double mocap_noise_m = 0.0;
  double mocap_jitter_ms = 0.0;
  std::uint64_t seed = 1;

  static Sensing from_section(const config::Section& s);
  /// The keys of the sensing section with their ranges (loading uses these tables).
  static const std::array<config::NumberKey<Sensing>, 4>& number_keys();
  static const std::array<config::IntegerKey<Sensing>, 1>& integer_keys();
};

enum class FleetGraph : unsigned char { complete, ring, leader_only };
const char* to_string(FleetGraph g) noexcept;

struct FleetVehicle {
  std::string name;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_W_m = Eigen::Vector3d::Zero();
  model::VehicleParams vehicle;
  std::string vehicle_file;
  double stop_s = -1.0;  ///< < 0: never

  /// The number keys of a fleet.vehicles entry with their ranges (loading uses this table).
  static const std::array<config::NumberKey<FleetVehicle>, 1>& number_keys();
};

struct FleetSpec {
  static constexpr std::size_t kMaxFleet = 32;
  std::vector<FleetVehicle> vehicles;
  FleetGraph graph = FleetGraph::complete;
  /// Whether j is a consensus neighbour of i (i != j).
  [[nodiscard]] bool edge(std::size_t i, std::size_t j) const noexcept;
};

struct Scenario {
  std::string name;
  std::string file;
  double duration_s = 0.0;
  model::VehicleParams vehicle;
  std::string vehicle_file;  ///< where the vehicle was found
  GainSet gains;
  guidance::Trajectory reference = guidance::Trajectory::hover(Eigen::Vector3d::Zero());
  Eigen::Vector3d initial_pos_W_m = Eigen::Vector3d::Zero();
  std::vector<guidance::Obstacle> obstacles;
  model::DisturbanceModel disturbance;
  Sensing sensing;
  std::optional<FleetSpec> fleet;

  /// Refuses (ConfigError) a scenario with an obstacle no zone can serve (unservable()).
  static Scenario load(const std::string& path);
  static Scenario from_section(const config::Section& s);
  /// The number keys at the top of a scenario file with their ranges (loading uses this table).
  static const std::array<config::NumberKey<Scenario>, 1>& number_keys();
  /// Empty, or why an obstacle cannot be avoided whatever the zone: it passes the leader faster
  /// than the reference may move (lfc.max_ref_speed_mps), or than the vehicle can brake for it
  /// (barrier_rate_ps x speed above g tan(max_tilt)), while its field can reach the leader.
  struct Unservable {
    std::size_t obstacle = 0;  ///< index in obstacles
    std::string reason;
  };
  [[nodiscard]] std::optional<Unservable> unservable() const;
};

}  // namespace lfc::scenario
