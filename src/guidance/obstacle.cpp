#include "lfc/guidance/obstacle.hpp"

#include "lfc/model/check.hpp"
#include "lfc/model/status.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::guidance {

double ObstacleState::clearance_m(const Eigen::Vector3d& p) const noexcept {
  const Eigen::Vector3d d = p - pos_W_m;
  if (shape == Shape::sphere) return d.norm() - radius_m;
  const double radial = d.head<2>().norm() - radius_m;           // > 0 outside the side wall
  const double vertical = std::abs(d.z()) - half_height_m;       // > 0 above/below the caps
  if (radial <= 0.0 && vertical <= 0.0) return std::max(radial, vertical);
  return std::hypot(std::max(radial, 0.0), std::max(vertical, 0.0));
}

bool ObstacleState::zone_contains(const Eigen::Vector3d& p) const noexcept {
  return clearance_m(p) <= zone_radius_m - radius_m;
}

Eigen::Vector3d ObstacleState::outward_normal(const Eigen::Vector3d& p) const noexcept {
  const Eigen::Vector3d d = p - pos_W_m;
  if (shape == Shape::sphere) {
    const double n = d.norm();
    return n > 1e-9 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
  }
  const double rho = d.head<2>().norm();
  const double radial = rho - radius_m;
  const double vertical = std::abs(d.z()) - half_height_m;
  const Eigen::Vector3d side = rho > 1e-9 ? Eigen::Vector3d(d.x() / rho, d.y() / rho, 0.0) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d cap(0.0, 0.0, d.z() >= 0.0 ? 1.0 : -1.0);
  if (radial <= 0.0 && vertical <= 0.0) return radial >= vertical ? side : cap;  // inside: nearest way out
  if (vertical <= 0.0) return side;  // beside the wall
  if (radial <= 0.0) return cap;     // above or below a cap
  const Eigen::Vector3d corner = radial * side + vertical * cap;  // beyond the rim
  return corner / corner.norm();
}

bool ObstacleState::valid() const noexcept {
  const bool extents_ok = extent_m.isZero(0.0) || (finite(extent_m) && extent_m.minCoeff() > 0.0);
  const bool height_ok = shape == Shape::sphere || (half_height_m > 0.0 && !std::isnan(half_height_m));
  return finite(pos_W_m) && finite(vel_W_mps) && finite(radius_m) && finite(zone_radius_m) && radius_m >= 0.0 &&
         zone_radius_m > radius_m && height_ok && finite(gain_mps) && gain_mps.minCoeff() >= 0.0 && extents_ok;
}

Obstacle::Obstacle(const ObstacleState& initial) : initial_(initial) {
  const Checker c("obstacle");
  c.require(initial.valid(), "radius_m", "needs finite values and 0 <= radius_m < zone_radius_m");
}

Obstacle::Obstacle(const ObstacleState& shape, WaypointPath path) : Obstacle(shape) { path_.emplace(std::move(path)); }

Obstacle Obstacle::from_section(const config::Section& s) {
  ObstacleState o;
  o.radius_m = s.number("radius_m", {0.0, 50.0});
  o.zone_radius_m = s.number("zone_radius_m", {0.01, 100.0});
  if (o.zone_radius_m <= o.radius_m) {
    throw s.error("zone_radius_m", "must be larger than radius_m (" + std::to_string(o.radius_m) + ")");
  }
  o.shape = s.choice("shape", "cylinder", {"cylinder", "sphere"}) == "sphere" ? Shape::sphere : Shape::cylinder;
  if (s.has("height_m")) {
    if (o.shape == Shape::sphere) throw s.error("height_m", "a sphere has no height (its size is radius_m)");
    o.half_height_m = 0.5 * s.number("height_m", {0.01, 1000.0});
  }
  if (s.has("zone_gain_mps")) {
    const auto a = s.numbers<3>("zone_gain_mps", {0.0, 20.0});
    o.gain_mps = {a[0], a[1], a[2]};
  }
  if (s.has("zone_extent_m")) {
    const auto c = s.numbers<3>("zone_extent_m", {0.01, 10.0});
    o.extent_m = {c[0], c[1], c[2]};
  }
  const bool has_path = s.has("waypoints");
  std::optional<WaypointPath> path;
  if (has_path) {
    if (s.has("position_m")) throw s.error("position_m", "give either position_m (with velocity_mps) or waypoints");
    if (s.has("velocity_mps")) throw s.error("velocity_mps", "a waypoints obstacle takes its velocity from the path");
    const config::Section w = s.section("waypoints");
    path.emplace(WaypointPath::from_section(w));
    w.finish();
  } else {
    const auto p = s.numbers<3>("position_m", {-1000.0, 1000.0});
    o.pos_W_m = {p[0], p[1], p[2]};
    const auto v = s.numbers<3>("velocity_mps", {0.0, 0.0, 0.0}, {-20.0, 20.0});
    o.vel_W_mps = {v[0], v[1], v[2]};
  }
  s.finish();
  return path ? Obstacle(o, std::move(*path)) : Obstacle(o);
}

ObstacleState Obstacle::sample(double t_s) const noexcept {
  ObstacleState o = initial_;
  if (path_) {
    const TrajectorySample p = path_->sample(t_s);
    o.pos_W_m = p.pos_W_m;
    o.vel_W_mps = p.vel_W_mps;
  } else {
    o.pos_W_m = initial_.pos_W_m + t_s * initial_.vel_W_mps;
  }
  return o;
}

}  // namespace lfc::guidance
