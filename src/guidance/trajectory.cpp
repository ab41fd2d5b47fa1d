#include "lfc/guidance/trajectory.hpp"

#include "lfc/model/check.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::guidance {
namespace {
constexpr double kMaxCoord_m = 1000.0;
constexpr config::Range kSpeedRange_mps{1e-3, 20.0};  // speed_mps, in a file and in code alike
}  // namespace

WaypointPath::WaypointPath(std::vector<Eigen::Vector3d> points_W_m, double speed_mps) : points_(std::move(points_W_m)) {
  const Checker c("waypoints");
  c.require(points_.size() >= 2, "points", "needs at least 2 points, got " + std::to_string(points_.size()));
  c.range("speed_mps", speed_mps, kSpeedRange_mps.min, kSpeedRange_mps.max);
  times_s_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double len = (points_[i] - points_[i - 1]).norm();
    c.require(len > 1e-6, "points", "point " + std::to_string(i) + " repeats the previous one");
    times_s_.push_back(times_s_.back() + len / speed_mps);
  }
  tangents_.assign(points_.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i + 1 < points_.size(); ++i) {
    tangents_[i] = (points_[i + 1] - points_[i - 1]) / (times_s_[i + 1] - times_s_[i - 1]);
  }
}

WaypointPath WaypointPath::from_section(const config::Section& s) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : s.sections("points")) {
    const Eigen::Vector3d v = read_vector3(p, "position_m");
    Checker(p).range("position_m", v, -kMaxCoord_m, kMaxCoord_m);
    p.finish();
    pts.push_back(v);
  }
  const double speed = s.number("speed_mps", kSpeedRange_mps);
  if (pts.size() < 2) throw s.error("points", "needs at least 2 points, got " + std::to_string(pts.size()));
  return WaypointPath(std::move(pts), speed);
}

TrajectorySample WaypointPath::sample(double t_s) const noexcept {
  TrajectorySample out;
  if (!(t_s > 0.0)) {
    out.pos_W_m = points_.front();
    return out;
  }
  if (t_s >= times_s_.back()) {
    out.pos_W_m = points_.back();
    return out;
  }
  const auto it = std::upper_bound(times_s_.begin(), times_s_.end(), t_s);
  const std::size_t i = static_cast<std::size_t>(it - times_s_.begin()) - 1;
  const double h = times_s_[i + 1] - times_s_[i];
  const double s = (t_s - times_s_[i]) / h;
  const Eigen::Vector3d& p0 = points_[i];
  const Eigen::Vector3d& p1 = points_[i + 1];
  const Eigen::Vector3d m0 = tangents_[i] * h;
  const Eigen::Vector3d m1 = tangents_[i + 1] * h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  out.pos_W_m = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  out.vel_W_mps = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  out.acc_W_mps2 = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  return out;
}

Trajectory Trajectory::hover(const Eigen::Vector3d& pos_W_m) {
  Trajectory t;
  t.type_ = Type::hover;
  t.center_ = pos_W_m;
  return t;
}

Trajectory Trajectory::circle(const Eigen::Vector3d& center_W_m, double radius_m, double rate_radps, double phase_rad) {
  Trajectory t;
  t.type_ = Type::circle;
  t.center_ = center_W_m;
  t.size_m_ = radius_m;
  t.rate_radps_ = rate_radps;
  t.phase_rad_ = phase_rad;
  return t;
}

Trajectory Trajectory::lemniscate(const Eigen::Vector3d& center_W_m, double half_width_m, double rate_radps,
                                  double phase_rad) {
  Trajectory t = circle(center_W_m, half_width_m, rate_radps, phase_rad);
  t.type_ = Type::lemniscate;
  return t;
}

Trajectory Trajectory::waypoints(WaypointPath path) {
  Trajectory t;
  t.type_ = Type::waypoints;
  t.path_.push_back(std::move(path));
  return t;
}

Trajectory Trajectory::from_section(const config::Section& s) {
  const std::string type = s.choice("type", {"hover", "circle", "lemniscate", "waypoints"});
  const config::Range coord{-kMaxCoord_m, kMaxCoord_m};
  Trajectory t;
  if (type == "hover") {
    const auto p = s.numbers<3>("position_m", coord);
    t = hover({p[0], p[1], p[2]});
  } else if (type == "circle" || type == "lemniscate") {
    const auto c = s.numbers<3>("center_m", coord);
    const double size = type == "circle" ? s.number("radius_m", {0.01, 100.0}) : s.number("half_width_m", {0.01, 100.0});
    const double rate = s.number("rate_radps", {-5.0, 5.0});
    const double phase = s.number("phase_rad", 0.0, {-100.0, 100.0});
    t = type == "circle" ? circle({c[0], c[1], c[2]}, size, rate, phase) : lemniscate({c[0], c[1], c[2]}, size, rate, phase);
  } else {
    t = waypoints(WaypointPath::from_section(s));
  }
  s.finish();
  return t;
}

TrajectorySample Trajectory::sample(double t_s) const noexcept {
  TrajectorySample out;
  const double phi = rate_radps_ * t_s + phase_rad_;
  const double w = rate_radps_;
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  switch (type_) {
    case Type::hover:
      out.pos_W_m = center_;
      break;
    case Type::circle:
      out.pos_W_m = center_ + size_m_ * Eigen::Vector3d(c, s, 0.0);
      out.vel_W_mps = size_m_ * w * Eigen::Vector3d(-s, c, 0.0);
      out.acc_W_mps2 = -size_m_ * w * w * Eigen::Vector3d(c, s, 0.0);
      break;
    case Type::lemniscate: {
      // y = A sin(phi) cos(phi) = A/2 sin(2 phi)
      const double s2 = std::sin(2.0 * phi);
      const double c2 = std::cos(2.0 * phi);
      out.pos_W_m = center_ + size_m_ * Eigen::Vector3d(s, 0.5 * s2, 0.0);
      out.vel_W_mps = size_m_ * w * Eigen::Vector3d(c, c2, 0.0);
      out.acc_W_mps2 = size_m_ * w * w * Eigen::Vector3d(-s, -2.0 * s2, 0.0);
      break;
    }
    case Type::waypoints:
      out = path_.front().sample(t_s);
      break;
  }
  return out;
}

}  // namespace lfc::guidance
