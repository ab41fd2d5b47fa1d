#include "lfc/guidance/lfc_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lfc::guidance {

const std::array<config::NumberKey<LfcConfig>, 14>& LfcConfig::number_keys() {
  using config::Range;
  using K = config::NumberKey<LfcConfig>;
  static const std::array<K, 14> keys{{
      {"zone_sigmas", &LfcConfig::zone_sigmas, Range{0.5, 10.0}},
      {"cutoff_sigmas", &LfcConfig::cutoff_sigmas, Range{2.0, 10.0}},
      {"lateral_gain", &LfcConfig::lateral_gain, Range{0.0, 10.0}},
      {"lateral_ramp_m", &LfcConfig::lateral_ramp_m, Range{1e-3, 10.0}},
      {"tie_break_m", &LfcConfig::tie_break_m, Range{1e-4, 10.0}},
      {"core_m", &LfcConfig::core_m, Range{1e-4, 1.0}},
      {"min_relative_speed_mps", &LfcConfig::min_relative_speed_mps, Range{1e-4, 10.0}},
      {"max_ref_speed_mps", &LfcConfig::max_ref_speed_mps, Range{0.1, 50.0}},
      {"max_pull_mps", &LfcConfig::max_pull_mps, Range{0.05, 50.0}},
      {"margin_m", &LfcConfig::margin_m, Range{0.0, 5.0}},
      {"barrier_rate_ps", &LfcConfig::barrier_rate_ps, Range{0.1, 20.0}},
      {"max_ref_accel_mps2", &LfcConfig::max_ref_accel_mps2, Range{0.1, 50.0}},
      {"vehicle_margin_m", &LfcConfig::vehicle_margin_m, Range{0.0, 5.0}},
      {"vehicle_zone_m", &LfcConfig::vehicle_zone_m, Range{0.01, 10.0}},
  }};
  return keys;
}

const std::array<config::IntegerKey<LfcConfig>, 1>& LfcConfig::integer_keys() {
  static const std::array<config::IntegerKey<LfcConfig>, 1> keys{{
      config::integer_key<&LfcConfig::max_obstacles>("max_obstacles", config::Range{1, 100000}),
  }};
  return keys;
}

LfcConfig LfcConfig::from_section(const config::Section& s) {
  LfcConfig c;
  c.k_s = read_vector3(s, "k_s", c.k_s);
  c.k_cl = read_vector3(s, "k_cl", c.k_cl);
  c.k_ob = read_vector3(s, "k_ob", c.k_ob);
  c.k_p = read_vector3(s, "k_p", c.k_p);
  c.k_d = read_vector3(s, "k_d", c.k_d);
  c.field_amplitude_mps = read_vector3(s, "field_amplitude_mps", c.field_amplitude_mps);
  c.k_f = read_vector3(s, "k_f", c.k_f);
  config::read_numbers(s, c, number_keys());
  config::read_numbers(s, c, integer_keys());
  c.field_at = s.choice("field_at", "reference", {"reference", "vehicle"}) == "vehicle" ? FieldPoint::vehicle
                                                                                       : FieldPoint::reference;
  c.validate(Checker(s));
  s.finish();
  return c;
}

void LfcConfig::validate(const Checker& c) const {
  c.range("k_s", k_s, 0.0, 10.0);
  c.range("k_cl", k_cl, 0.0, 100.0);
  c.range("k_ob", k_ob, 0.0, 100.0);
  c.range("k_p", k_p, 0.0, 100.0);
  c.range("k_d", k_d, 0.0, 100.0);
  c.range("field_amplitude_mps", field_amplitude_mps, 0.0, 20.0);
  c.range("k_f", k_f, 0.0, 100.0);
  c.numbers(*this, number_keys());
  c.numbers(*this, integer_keys());
  // The rule between keys.
  c.require(tie_break_m <= lateral_ramp_m, "tie_break_m",
            "must be at most lateral_ramp_m (" + config::format_number(lateral_ramp_m) + ")");
}

namespace {

// The side every tie goes to: left of the leader's horizontal motion, +y for a hovering leader.
Eigen::Vector2d preferred_side(const TrajectorySample& leader, double min_speed) noexcept {
  const Eigen::Vector2d v = leader.vel_W_mps.head<2>();
  const double n = v.norm();
  return n >= min_speed ? Eigen::Vector2d(-v.y() / n, v.x() / n) : Eigen::Vector2d::UnitY();
}

}  // namespace

LfcGenerator::LfcGenerator(const LfcConfig& config, double body_radius_m)
    : config_(config), keep_out_m_(body_radius_m + config.margin_m), strengths_(config.max_obstacles, 0.0),
      combined_(config.max_obstacles), constraints_(config.max_obstacles) {
  config_.validate(Checker("lfc"));
  Checker("lfc").range("body_radius_m", body_radius_m, 0.0, 5.0);
}

void LfcGenerator::reset(const Eigen::Vector3d& ref_pos_W_m) noexcept {
  state_ = LfcState{};
  state_.output.pos_W_m = ref_pos_W_m;
  state_.initialized = true;
}

Eigen::Vector3d LfcGenerator::field(const Eigen::Vector3d& p, const TrajectorySample& leader,
                                    std::span<const ObstacleState> obstacles, std::span<double> g_out) const noexcept {
  const double q_cut = 0.5 * config_.cutoff_sigmas * config_.cutoff_sigmas;
  const double g_cut = std::exp(-q_cut);
  const double core2 = config_.core_m * config_.core_m;
  const Eigen::Vector2d side = preferred_side(leader, config_.min_relative_speed_mps);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t m = 0; m < obstacles.size(); ++m) {
    const ObstacleState& o = obstacles[m];
    if (m < g_out.size()) g_out[m] = 0.0;
    // d: from the obstacle's axis (cylinder, within its height) or centre (sphere) to p.
    Eigen::Vector3d d = p - o.pos_W_m;
    Eigen::Vector3d D;  // from the nearest surface point, zero inside
    if (o.shape == Shape::sphere) {
      const double n = d.norm();
      D = n > o.radius_m ? Eigen::Vector3d(d * ((n - o.radius_m) / n)) : Eigen::Vector3d::Zero();
    } else {
      const double rho = d.head<2>().norm();
      const double dz = std::abs(d.z()) - o.half_height_m;
      const double dz_out = dz > 0.0 ? std::copysign(dz, d.z()) : 0.0;
      d.z() = dz_out;  // the direction is horizontal beside the wall, vertical beyond the caps
      const double radial_part = rho > o.radius_m ? (rho - o.radius_m) / rho : 0.0;
      D = Eigen::Vector3d(d.x() * radial_part, d.y() * radial_part, dz_out);
    }
    const Eigen::Vector3d c = o.extent_m.isZero(0.0)
                                  ? Eigen::Vector3d::Constant((o.zone_radius_m - o.radius_m) / config_.zone_sigmas)
                                  : o.extent_m;
    const double q = 0.5 * D.cwiseQuotient(c).squaredNorm();
    if (q >= q_cut) continue;
    const double g = (std::exp(-q) - g_cut) / (1.0 - g_cut);
    const Eigen::Vector3d& a = o.gain_mps.isZero(0.0) ? config_.field_amplitude_mps : o.gain_mps;

    // Approach direction of the obstacle relative to the leader (horizontal). The lateral part
    // is about passing: its weight fades linearly to zero below min_relative_speed_mps, so that
    // with nothing moving relative to the leader the field is radial and the reference rests.
    // A vehicle of the fleet: relative to this vehicle's reference, and never flipped (header).
    const Eigen::Vector2d w = (o.vel_W_mps - (o.vehicle ? state_.output.vel_W_mps : leader.vel_W_mps)).head<2>();
    const double w_norm = w.norm();
    const double passing = std::min(1.0, w_norm / config_.min_relative_speed_mps);
    Eigen::Vector3d dir = d / std::sqrt(d.squaredNorm() + core2);
    if (passing > 0.0) {
      // Each obstacle's own side, its tie going to the one preferred side: two obstacles
      // approaching from opposite directions agree on it instead of cancelling.
      Eigen::Vector2d l(-w.y() / w_norm, w.x() / w_norm);  // z x w
      if (!o.vehicle && l.dot(side) < 0.0) l = -l;
      const double lambda = config_.lateral_gain *
                            std::clamp((d.head<2>().dot(l) + config_.tie_break_m) / config_.lateral_ramp_m, -1.0, 1.0);
      dir += passing * lambda * Eigen::Vector3d(l.x(), l.y(), 0.0);
    }
    v += g * a.cwiseProduct(dir);
    if (m < g_out.size()) g_out[m] = g;
  }
  return v;
}

Eigen::Vector3d LfcGenerator::barrier(const Eigen::Vector3d& r, Eigen::Vector3d u, std::span<const ObstacleState> obstacles,
                                      const Eigen::Vector3d& fallback) noexcept {
  const double rate = config_.barrier_rate_ps;
  state_.barrier_active = 0;
  state_.overrun_obstacles = 0;
  state_.min_keep_out_clearance_m = std::numeric_limits<double>::infinity();
  // Obstacle o's keep-out as a half-space of rates: n . u >= n . v_o - rate h =: b. Only those
  // that can bind at the speed limit are kept.
  std::size_t count = 0;
  for (const ObstacleState& o : obstacles) {
    const double h = o.clearance_m(r) - keep_out_m_;
    state_.min_keep_out_clearance_m = std::min(state_.min_keep_out_clearance_m, h);
    if (rate * h > config_.max_ref_speed_mps + o.vel_W_mps.norm()) continue;  // cannot bind
    Eigen::Vector3d n = o.outward_normal(r);
    if (n.isZero(0.0)) n = fallback;
    constraints_[count++] = {n, n.dot(o.vel_W_mps) - rate * h, 0.0};
  }
  // The least change of u that satisfies all of them: Hildreth's iteration on the dual (each
  // multiplier in turn, kept >= 0), which converges to the projection onto the intersection
  // also where two constraints nearly face each other (the mouth of a narrow passage), where
  // projecting onto one constraint after the other creeps.
  const std::span<Constraint> cs(constraints_.data(), count);
  for (const Constraint& c : cs) {
    if (c.n.dot(u) < c.b) ++state_.barrier_active;
  }
  if (state_.barrier_active > 0) {
    for (int pass = 0; pass < kBarrierPasses; ++pass) {
      double largest = 0.0;
      for (Constraint& c : cs) {
        const double lambda = std::max(0.0, c.lambda + (c.b - c.n.dot(u)) / c.n.squaredNorm());
        u += (lambda - c.lambda) * c.n;
        largest = std::max(largest, std::abs(lambda - c.lambda));
        c.lambda = lambda;
      }
      if (largest < 1e-12) break;
    }
  }
  const double speed = u.norm();
  if (speed > config_.max_ref_speed_mps) u *= config_.max_ref_speed_mps / speed;
  // Left violated (beyond the iteration's tolerance): no rate within the speed limit holds this
  // keep-out, or no rate at all holds all of them.
  for (const Constraint& c : cs) {
    if (c.b - c.n.dot(u) > kBarrierTolerance_mps) ++state_.overrun_obstacles;
  }
  return u;
}

ObstacleState LfcGenerator::vehicle_obstacle(const FleetMember& m) const noexcept {
  ObstacleState o;
  o.pos_W_m = m.pos_W_m;
  o.vel_W_mps = m.vel_W_mps;
  o.shape = Shape::sphere;
  o.radius_m = m.body_radius_m + config_.vehicle_margin_m;
  o.zone_radius_m = o.radius_m + config_.vehicle_zone_m;
  o.vehicle = true;
  return o;
}

Status LfcGenerator::step(const TrajectorySample& leader, const VehicleSample& vehicle,
                          std::span<const ObstacleState> obstacles, double dt_s) noexcept {
  const std::size_t used = std::min(obstacles.size(), config_.max_obstacles);
  return step_on(leader, vehicle, obstacles.first(used), obstacles.size() - used, Eigen::Vector3d::Zero(), dt_s);
}

Status LfcGenerator::step(const TrajectorySample& leader, const VehicleSample& vehicle,
                          std::span<const ObstacleState> obstacles, const Fleet& fleet, double dt_s) noexcept {
  if (fleet.others.empty() && fleet.offset_m.isZero(0.0)) return step(leader, vehicle, obstacles, dt_s);
  for (const FleetMember& m : fleet.others) {
    if (!finite(m.pos_W_m) || !finite(m.vel_W_mps) || !finite(m.offset_m) || !std::isfinite(m.body_radius_m)) {
      return Status::nonfinite_input;
    }
  }
  TrajectorySample own = leader;  // L_i = L + d_i
  own.pos_W_m += fleet.offset_m;
  // The obstacles, then the other vehicles, into one span (at most max_obstacles).
  std::size_t n = 0;
  for (const ObstacleState& o : obstacles) {
    if (n == combined_.size()) break;
    combined_[n++] = o;
  }
  for (const FleetMember& m : fleet.others) {
    if (n == combined_.size()) break;
    combined_[n++] = vehicle_obstacle(m);
  }
  const std::size_t ignored = obstacles.size() + fleet.others.size() - n;
  // Consensus: the mean over the neighbours of (p_j - d_j) - (r - d_i).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t neighbours = 0;
  const Eigen::Vector3d own_centre = state_.output.pos_W_m - fleet.offset_m;
  for (const FleetMember& m : fleet.others) {
    if (!m.neighbour) continue;
    sum += (m.pos_W_m - m.offset_m) - own_centre;
    ++neighbours;
  }
  const Eigen::Vector3d term =
      neighbours > 0 ? Eigen::Vector3d(config_.k_f.cwiseProduct(sum) / static_cast<double>(neighbours))
                     : Eigen::Vector3d::Zero();
  return step_on(own, vehicle, std::span<const ObstacleState>(combined_.data(), n), ignored, term, dt_s);
}

Status LfcGenerator::step_on(const TrajectorySample& leader, const VehicleSample& vehicle,
                             std::span<const ObstacleState> obs, std::size_t ignored,
                             const Eigen::Vector3d& formation_term, double dt_s) noexcept {
  if (!valid_dt(dt_s, 0.5)) return Status::bad_dt;
  if (!finite(leader.pos_W_m) || !finite(leader.vel_W_mps) || !finite(leader.acc_W_mps2) ||
      !finite(vehicle.pos_W_m) || !finite(vehicle.vel_W_mps)) {
    return Status::nonfinite_input;
  }
  const std::size_t used = obs.size();
  for (const ObstacleState& o : obs) {
    if (!o.valid()) return Status::nonfinite_input;
  }
  if (!state_.initialized) reset(vehicle.pos_W_m);

  const Eigen::Vector3d r = state_.output.pos_W_m;
  const Eigen::Vector3d& p = vehicle.pos_W_m;
  const Eigen::Vector3d& v = vehicle.vel_W_mps;
  const std::span<double> g(strengths_.data(), used);
  const Eigen::Vector3d v_ob = field(config_.field_at == FieldPoint::vehicle ? p : r, leader, obs, g);

  // (12) with (13) and (11); dr/dt appears on both sides (through e_hat_dot and dE/dt):
  //   dr/dt (1 + K_ob + K_D) = K_S v_L + P + K_ob (v_L + V_ob) + K_P (p - r) + K_D v
  // with the leader's pull P = K_CL (L - r) bounded, so that a leader beyond an obstacle cannot
  // drag the reference through it.
  const Eigen::Vector3d E = p - r;  // (11), with e_j = 0
  Eigen::Vector3d pull = config_.k_cl.cwiseProduct(leader.pos_W_m - r);
  const double pull_norm = pull.norm();
  if (pull_norm > config_.max_pull_mps) pull *= config_.max_pull_mps / pull_norm;
  Eigen::Vector3d rhs = config_.k_s.cwiseProduct(leader.vel_W_mps) + pull +
                        config_.k_ob.cwiseProduct(leader.vel_W_mps + v_ob) + config_.k_p.cwiseProduct(E) +
                        config_.k_d.cwiseProduct(v);
  if (!formation_term.isZero(0.0)) rhs += formation_term;  // a fleet's consensus (none: untouched)
  Eigen::Vector3d r_dot = rhs.cwiseQuotient(Eigen::Vector3d::Ones() + config_.k_ob + config_.k_d);
  const double speed = r_dot.norm();
  if (speed > config_.max_ref_speed_mps) r_dot *= config_.max_ref_speed_mps / speed;
  // The rate changes by at most max_ref_accel per second: a reference the vehicle can follow
  // (and whose acceleration feed-forward is its true one). reset() starts the rate at zero:
  // engaging is bumpless for a vehicle at rest. The keep-out barrier comes after, and may exceed
  // the limit: an obstacle that appears on the reference, or closes faster than the limit allows
  // to brake, is a matter of safety, not of smoothness.
  const Eigen::Vector3d change = r_dot - state_.output.vel_W_mps;
  const double step_max = config_.max_ref_accel_mps2 * dt_s;
  if (change.norm() > step_max) r_dot = state_.output.vel_W_mps + change * (step_max / change.norm());
  const Eigen::Vector2d side = preferred_side(leader, config_.min_relative_speed_mps);
  r_dot = barrier(r, r_dot, obs, Eigen::Vector3d(side.x(), side.y(), 0.0));

  // Feed-forward: the reference's own acceleration (the leader's, plus the field's and the
  // barrier's braking), differenced and low-passed (from zero at reset).
  const Eigen::Vector3d accel = (r_dot - state_.output.vel_W_mps) / dt_s;
  const double alpha = dt_s / (kAccelFilter_s + dt_s);
  state_.output.acc_W_mps2 += alpha * (accel - state_.output.acc_W_mps2);
  state_.output.pos_W_m = r + dt_s * r_dot;
  state_.output.vel_W_mps = r_dot;
  state_.v_ob_W_mps = v_ob;
  state_.e_hat_dot_mps = leader.vel_W_mps + v_ob - r_dot;  // (13)
  state_.consensus_E_m = E;
  state_.closed_loop_error_m = leader.pos_W_m - r;
  state_.max_field = 0.0;
  state_.active_obstacles = 0;
  for (double gm : g) {
    state_.max_field = std::max(state_.max_field, gm);
    if (gm > 0.0) ++state_.active_obstacles;
  }
  state_.formation_term_mps = formation_term;
  state_.obstacles_ignored = ignored;
  last_count_ = used;
  return Status::ok;
}

}  // namespace lfc::guidance
