#include "lfc/guidance/lfc_generator.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::guidance {

LfcConfig LfcConfig::from_section(const config::Section& s) {
  LfcConfig c;
  c.k_s = read_vector3(s, "k_s", c.k_s);
  c.k_cl = read_vector3(s, "k_cl", c.k_cl);
  c.k_ob = read_vector3(s, "k_ob", c.k_ob);
  c.k_p = read_vector3(s, "k_p", c.k_p);
  c.k_d = read_vector3(s, "k_d", c.k_d);
  c.field_amplitude_mps = read_vector3(s, "field_amplitude_mps", c.field_amplitude_mps);
  c.zone_sigmas = s.number("zone_sigmas", c.zone_sigmas, {});
  c.cutoff_sigmas = s.number("cutoff_sigmas", c.cutoff_sigmas, {});
  c.lateral_gain = s.number("lateral_gain", c.lateral_gain, {});
  c.lateral_ramp_m = s.number("lateral_ramp_m", c.lateral_ramp_m, {});
  c.tie_break_m = s.number("tie_break_m", c.tie_break_m, {});
  c.core_m = s.number("core_m", c.core_m, {});
  c.min_relative_speed_mps = s.number("min_relative_speed_mps", c.min_relative_speed_mps, {});
  c.max_ref_speed_mps = s.number("max_ref_speed_mps", c.max_ref_speed_mps, {});
  c.max_obstacles = static_cast<std::size_t>(s.integer("max_obstacles", 1024, {1, 100000}));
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
  c.range("zone_sigmas", zone_sigmas, 0.5, 10.0);
  c.range("cutoff_sigmas", cutoff_sigmas, 2.0, 10.0);
  c.range("lateral_gain", lateral_gain, 0.0, 10.0);
  c.range("lateral_ramp_m", lateral_ramp_m, 1e-3, 10.0);
  c.range("tie_break_m", tie_break_m, 1e-4, lateral_ramp_m);
  c.range("core_m", core_m, 1e-4, 1.0);
  c.range("min_relative_speed_mps", min_relative_speed_mps, 1e-4, 10.0);
  c.range("max_ref_speed_mps", max_ref_speed_mps, 0.1, 50.0);
  c.range("max_obstacles", static_cast<double>(max_obstacles), 1.0, 100000.0);
}

LfcGenerator::LfcGenerator(const LfcConfig& config) : config_(config), strengths_(config.max_obstacles, 0.0) {
  config_.validate(Checker("lfc"));
}

void LfcGenerator::reset(const Eigen::Vector3d& ref_pos_W_m) noexcept {
  state_ = LfcState{};
  state_.output.pos_W_m = ref_pos_W_m;
  state_.initialized = true;
}

Eigen::Vector3d LfcGenerator::field(const Eigen::Vector3d& p, const TrajectorySample& leader,
                                    std::span<const ObstacleState> obstacles, std::span<double> g_out) const noexcept {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  const double q_cut = 0.5 * config_.cutoff_sigmas * config_.cutoff_sigmas;
  const double g_cut = std::exp(-q_cut);
  const double core2 = config_.core_m * config_.core_m;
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
      const double radial = rho > o.radius_m ? (rho - o.radius_m) / rho : 0.0;
      D = Eigen::Vector3d(d.x() * radial, d.y() * radial, dz_out);
    }
    const double c = (o.zone_radius_m - o.radius_m) / config_.zone_sigmas;
    const double q = D.squaredNorm() / (2.0 * c * c);
    if (q >= q_cut) continue;
    const double g = (std::exp(-q) - g_cut) / (1.0 - g_cut);

    // Approach direction of the obstacle relative to the leader (horizontal).
    Eigen::Vector2d w = (o.vel_W_mps - leader.vel_W_mps).head<2>();
    if (w.norm() >= config_.min_relative_speed_mps) {
      w.normalize();
    } else {
      w = (leader.pos_W_m - o.pos_W_m).head<2>();
      w = w.norm() > 1e-3 ? Eigen::Vector2d(w.normalized()) : Eigen::Vector2d::UnitX();
    }
    const Eigen::Vector3d lateral(-w.y(), w.x(), 0.0);  // z x w
    const double lambda =
        config_.lateral_gain * std::clamp((d.dot(lateral) + config_.tie_break_m) / config_.lateral_ramp_m, -1.0, 1.0);
    const Eigen::Vector3d dir = d / std::sqrt(d.squaredNorm() + core2) + lambda * lateral;
    v += g * config_.field_amplitude_mps.cwiseProduct(dir);
    if (m < g_out.size()) g_out[m] = g;
  }
  return v;
}

Status LfcGenerator::step(const TrajectorySample& leader, const VehicleSample& vehicle,
                          std::span<const ObstacleState> obstacles, double dt_s) noexcept {
  if (!valid_dt(dt_s, 0.5)) return Status::bad_dt;
  if (!finite(leader.pos_W_m) || !finite(leader.vel_W_mps) || !finite(leader.acc_W_mps2) ||
      !finite(vehicle.pos_W_m) || !finite(vehicle.vel_W_mps)) {
    return Status::nonfinite_input;
  }
  const std::size_t used = std::min(obstacles.size(), config_.max_obstacles);
  const std::span<const ObstacleState> obs = obstacles.first(used);
  for (const ObstacleState& o : obs) {
    if (!o.valid()) return Status::nonfinite_input;
  }
  if (!state_.initialized) reset(vehicle.pos_W_m);

  const std::span<double> g(strengths_.data(), used);
  const Eigen::Vector3d v_ob = field(vehicle.pos_W_m, leader, obs, g);
  const Eigen::Vector3d& r = state_.output.pos_W_m;
  const Eigen::Vector3d& p = vehicle.pos_W_m;
  const Eigen::Vector3d& v = vehicle.vel_W_mps;

  // (12) with (13) and (11); dr/dt appears on both sides (through e_hat_dot and dE/dt):
  //   dr/dt (1 + K_ob + K_D) = K_S v_L + K_CL (L - r) + K_ob (v_L + V_ob) + K_P (p - r) + K_D v
  const Eigen::Vector3d E = p - r;  // (11), with e_j = 0
  const Eigen::Vector3d rhs = config_.k_s.cwiseProduct(leader.vel_W_mps) +
                              config_.k_cl.cwiseProduct(leader.pos_W_m - r) +
                              config_.k_ob.cwiseProduct(leader.vel_W_mps + v_ob) + config_.k_p.cwiseProduct(E) +
                              config_.k_d.cwiseProduct(v);
  Eigen::Vector3d r_dot = rhs.cwiseQuotient(Eigen::Vector3d::Ones() + config_.k_ob + config_.k_d);
  const double speed = r_dot.norm();
  if (speed > config_.max_ref_speed_mps) r_dot *= config_.max_ref_speed_mps / speed;

  state_.output.pos_W_m = r + dt_s * r_dot;
  state_.output.vel_W_mps = r_dot;
  state_.output.acc_W_mps2 = leader.acc_W_mps2;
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
  state_.obstacles_ignored = obstacles.size() - used;
  last_count_ = used;
  return Status::ok;
}

}  // namespace lfc::guidance
