#pragma once
// lfc::guidance::Trajectory: the virtual leader (the paper's ideal reference): hover, circle,
// lemniscate (of Gerono) or waypoints, each giving position, velocity and acceleration at t.
//
//   hover:      p = position_m
//   circle:     p = c + R (cos phi, sin phi, 0),                phi = rate t + phase
//   lemniscate: p = c + A (sin phi, sin phi cos phi, 0),        phi = rate t + phase
//   waypoints:  cubic Hermite through the points, segment time = length / speed_mps, tangent
//               velocities from the neighbours (Catmull-Rom), zero velocity at both ends, so the
//               velocity is continuous; holds the last point afterwards.
// Units: m, m/s, m/s^2, rad, rad/s; frame W (ENU).
// YAML: {type: hover, position_m: [x, y, z]}
//       {type: circle, center_m: [..], radius_m: R, rate_radps: w, phase_rad: p}
//       {type: lemniscate, center_m: [..], half_width_m: A, rate_radps: w, phase_rad: p}
//       {type: waypoints, points: [{position_m: [..]}, ...], speed_mps: v}
//
// Construction allocates (waypoints) and throws ConfigError; sample() is RT-safe and const.

#include "lfc/common/config.hpp"

#include <Eigen/Core>

#include <vector>

namespace lfc::guidance {

struct TrajectorySample {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_W_mps2 = Eigen::Vector3d::Zero();
};

/// A path through points with smooth velocity (used by the leader and by moving obstacles).
class WaypointPath {
 public:
  /// At least 2 points, speed_mps > 0. Throws ConfigError("waypoints: ...") otherwise.
  WaypointPath(std::vector<Eigen::Vector3d> points_W_m, double speed_mps);
  /// Reads `points: [{position_m: [..]}, ...]` and `speed_mps` from s.
  static WaypointPath from_section(const config::Section& s);
  [[nodiscard]] TrajectorySample sample(double t_s) const noexcept;
  [[nodiscard]] double duration_s() const noexcept { return times_s_.back(); }

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> tangents_;  // velocity at each point
  std::vector<double> times_s_;            // arrival time at each point
};

class Trajectory {
 public:
  enum class Type { hover, circle, lemniscate, waypoints };

  static Trajectory hover(const Eigen::Vector3d& pos_W_m);
  static Trajectory circle(const Eigen::Vector3d& center_W_m, double radius_m, double rate_radps, double phase_rad);
  static Trajectory lemniscate(const Eigen::Vector3d& center_W_m, double half_width_m, double rate_radps,
                               double phase_rad);
  static Trajectory waypoints(WaypointPath path);
  /// Reads one of the YAML forms above; rejects unknown keys and out-of-range values.
  static Trajectory from_section(const config::Section& s);

  /// RT-safe. t_s is simulated/flight time since the start of the trajectory.
  [[nodiscard]] TrajectorySample sample(double t_s) const noexcept;
  [[nodiscard]] Type type() const noexcept { return type_; }

 private:
  Trajectory() = default;
  Type type_ = Type::hover;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double size_m_ = 0.0;
  double rate_radps_ = 0.0;
  double phase_rad_ = 0.0;
  std::vector<WaypointPath> path_;  // one element for waypoints
};

}  // namespace lfc::guidance
