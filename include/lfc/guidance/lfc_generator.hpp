#pragma once
// lfc::guidance::LfcGenerator: the obstacle-aware leader-follower-consensus reference generator
// (paper eqs. (11)-(15)), the topmost layer: it turns the virtual leader (ideal reference) and
// the obstacles into the reference r that the position controller follows.
//
// As implemented (per axis, gains are diagonal; docs/guidance.md maps each term to the paper and
// lists every departure from it with its reason):
//   leader L (ideal reference), vehicle p, generator output r (the LFC reference)
//   e_i = r - p            vehicle tracking error;  e_j = 0 (the virtual leader tracks ideally)
//   E   = e_j - e_i = p - r,  dE/dt = v - dr/dt                                          (11)
//   ê'  = (v_L + V_ob) - dr/dt   (the rate of the agent's reference, not the measured v) (13)
//   dr/dt = K_S v_L + P + K_ob ê' + K_P E + K_D dE/dt,   P = sat(K_CL (L - r), max_pull)  (12)
//         solved for dr/dt, which appears on both sides:
//   u = [K_S v_L + P + K_ob (v_L + V_ob(r)) + K_P E + K_D v] / (1 + K_ob + K_D),  |u| <= max_ref_speed
//   V_ob(q) = sum_m g_m(q) a_m (.) (n_m(q) + pass_m lambda_m(q) l_m)                  (14), (15)
//   g_m(q)  = exp(-sum_i D_i^2 / (2 c_i^2)), D = q minus the nearest point of obstacle m's shape,
//             c = the obstacle's zone extent (or (zone_radius - radius) / zone_sigmas); smoothly
//             cut to 0 beyond cutoff_sigmas; a_m the obstacle's zone gain (or field_amplitude)
//   n_m     = radial direction away from the obstacle axis/centre, d / sqrt(|d|^2 + core^2)
//   l_m     = the horizontal side of obstacle m's path: z x w_m / |w_m| (w_m its velocity
//             relative to the leader), turned to the preferred side s (left of the leader's
//             motion; +y for a hovering leader) when it points away from it, so that symmetric
//             obstacles push to the same side instead of cancelling
//   lambda_m = lateral_gain * clamp((d_m . l_m + tie_break) / lateral_ramp, -1, 1)
//   pass_m  = min(1, |w_m| / min_relative_speed): no passing side when nothing moves relative to
//             the leader (the field is radial, a reference held off by it rests)
//   then |u - previous dr/dt| <= max_ref_accel dt (a reference the vehicle can follow), then the
//   barrier: for every obstacle, with h_m = clearance(r) - (body_radius + margin) and n the
//   outward normal at r, u is corrected by the least change (the projection onto all the
//   constraints together, Hildreth's dual iteration) that satisfies
//       n . (u - v_m) >= -barrier_rate * h_m
//   so the reference never enters the keep-out of any obstacle, approaches it at most at
//   barrier_rate times the distance left (a first-order approach matched to the position loop),
//   and a passage narrower than the keep-out on both sides is closed: the reference holds before
//   it. The barrier may exceed the acceleration limit (safety first). dr/dt = u; r += dt u.
// A fleet (step with a Fleet; docs/guidance.md, "A fleet"): vehicle i follows the shared virtual
// leader shifted by its formation offset, L_i = L + d_i, plus a consensus term over its
// neighbours j in the graph, each seen by its position minus its offset (what its odometry gives):
//   rhs += K_F mean_j ((p_j - d_j) - (r - d_i))
// and every other vehicle is a moving obstacle of the field and the barrier: a sphere of its
// body radius plus vehicle_margin_m, with a zone vehicle_zone_m wider, moving at its velocity;
// its lateral side l = z x (v_j - dr/dt) / |.| (the relative motion, unflipped): for two vehicles
// meeting, v_j - v_i and v_i - v_j are opposite, so each passes the other on its own right. With
// no other vehicle and d_i = 0, step(.., fleet, ..) is step(..) bit for bit.
// The field is evaluated at the reference r, not at the measured vehicle: evaluated at p it closes
// a loop through the position loop whose gain (the field's gradient, 20-45 1/s) is far above that
// loop's bandwidth (2 rad/s), and the reference oscillated whenever the leader stayed in a zone.
// The vehicle still enters through E and dE/dt. V_ob is continuous in the evaluation point.
// r is integrated with explicit Euler at the caller's dt_s; r starts at the vehicle position
// (first step or reset()). The acceleration feed-forward passed on is the reference's own
// (the change of dr/dt, low-passed over kAccelFilter_s, from zero at reset): it includes the
// barrier's braking, which the position loop would otherwise follow late.
//
// Threading: one owner. step() is RT-safe: no allocation (per-obstacle log storage is sized at
// construction by max_obstacles), no exceptions. Obstacles beyond max_obstacles are ignored and
// counted in state().obstacles_ignored. Any NaN/inf in the inputs: Status::nonfinite_input,
// the output is held.

#include "lfc/common/config.hpp"
#include "lfc/guidance/obstacle.hpp"
#include "lfc/guidance/trajectory.hpp"
#include "lfc/model/check.hpp"
#include "lfc/model/status.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace lfc::guidance {

/// Where V_ob is evaluated: at the reference (the default; docs/guidance.md says why) or at the
/// measured vehicle as the paper writes it (kept to reproduce and compare).
enum class FieldPoint : unsigned char { reference, vehicle };

/// Defaults equal config/gains/default.yaml (the tuned set, docs/guidance.md).
struct LfcConfig {
  Eigen::Vector3d k_s = Eigen::Vector3d::Ones();
  Eigen::Vector3d k_cl = Eigen::Vector3d::Constant(2.5);
  Eigen::Vector3d k_ob = Eigen::Vector3d::Constant(4.0);
  Eigen::Vector3d k_p = Eigen::Vector3d::Constant(0.2);
  Eigen::Vector3d k_d = Eigen::Vector3d::Constant(0.1);
  Eigen::Vector3d field_amplitude_mps{6.0, 6.0, 6.0};  ///< a_x, a_y, a_z of (15)
  double zone_sigmas = 2.25;
  double cutoff_sigmas = 4.0;
  double lateral_gain = 1.5;
  double lateral_ramp_m = 0.2;
  double tie_break_m = 0.05;
  double core_m = 0.05;
  double min_relative_speed_mps = 0.02;
  double max_ref_speed_mps = 3.0;
  double max_pull_mps = 2.0;     ///< bound on |K_CL (L - r)|: the leader's pull while held off
  double margin_m = 0.10;        ///< keep-out = body radius + margin from every obstacle surface
  double barrier_rate_ps = 2.0;  ///< 1/s: fastest approach to the keep-out per metre left
  double max_ref_accel_mps2 = 5.0;  ///< bound on the change of dr/dt per second
  FieldPoint field_at = FieldPoint::reference;  ///< `field_at: reference | vehicle`
  std::size_t max_obstacles = 1024;
  // A fleet (step with a Fleet only).
  Eigen::Vector3d k_f = Eigen::Vector3d::Constant(0.5);  ///< consensus gain over the neighbours
  double vehicle_margin_m = 0.15;  ///< another vehicle's obstacle radius: its body radius plus this
  double vehicle_zone_m = 0.40;    ///< its detection zone: that radius plus this

  /// YAML `lfc:` section, keys as the member names, each optional (default above). Throws ConfigError.
  /// The one (key, range) tables of the number keys, read by from_section and checked by
  /// validate() (the vector gains keep their ranges in validate()).
  static const std::array<config::NumberKey<LfcConfig>, 14>& number_keys();
  static const std::array<config::IntegerKey<LfcConfig>, 1>& integer_keys();
  static LfcConfig from_section(const config::Section& s);
  void validate(const Checker& c) const;
};

struct VehicleSample {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
};

/// Another vehicle as vehicle i sees it (offline: the truth or its sensed state; in the daemon:
/// its odometry).
struct FleetMember {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< its formation offset d_j
  double body_radius_m = 0.0;
  bool neighbour = false;  ///< an edge of i's consensus graph (every member is an obstacle)
};

/// Vehicle i's place in the fleet.
struct Fleet {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< d_i
  std::span<const FleetMember> others;
};

struct LfcOutput {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();     ///< r, the reference for the position loop
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();   ///< dr/dt
  Eigen::Vector3d acc_W_mps2 = Eigen::Vector3d::Zero();  ///< feed-forward: d(dr/dt)/dt, low-passed
};

/// Loggable terms of the last step.
struct LfcState {
  LfcOutput output;
  Eigen::Vector3d v_ob_W_mps = Eigen::Vector3d::Zero();   ///< V_ob at the vehicle
  Eigen::Vector3d e_hat_dot_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d consensus_E_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d closed_loop_error_m = Eigen::Vector3d::Zero();  ///< L - r (L_i in a fleet)
  Eigen::Vector3d formation_term_mps = Eigen::Vector3d::Zero();  ///< K_F mean_j (...), a fleet's
  double max_field = 0.0;             ///< max over obstacles of g_m at the reference
  std::size_t active_obstacles = 0;   ///< obstacles with g_m > 0
  std::size_t obstacles_ignored = 0;  ///< beyond max_obstacles
  std::size_t barrier_active = 0;     ///< obstacles whose keep-out corrected the rate this step
  /// Obstacles closing on the reference faster than max_ref_speed_mps lets it get away, or
  /// whose keep-out could not be kept together with the others (a closing pinch).
  std::size_t overrun_obstacles = 0;
  double min_keep_out_clearance_m = 0.0;  ///< min over obstacles of clearance(r) - keep-out
  bool initialized = false;
};

class LfcGenerator {
 public:
  static constexpr double kAccelFilter_s = 0.05;  ///< time constant of the feed-forward's low-pass
  static constexpr int kBarrierPasses = 50;  ///< Hildreth passes over the active keep-outs, at most
  static constexpr double kBarrierTolerance_mps = 1e-3;  ///< a keep-out violated by more is overrun

  /// body_radius_m: the vehicle's (centre to propeller tip), for the keep-out. Throws
  /// ConfigError on a bad config. Allocates the per-obstacle log storage.
  LfcGenerator(const LfcConfig& config, double body_radius_m);

  /// Starts r at ref_pos_W_m with zero rate (engage, or re-engage after a failsafe). RT-safe.
  void reset(const Eigen::Vector3d& ref_pos_W_m) noexcept;
  /// One step of (12). dt_s in (0, 0.5]. RT-safe.
  Status step(const TrajectorySample& leader, const VehicleSample& vehicle, std::span<const ObstacleState> obstacles,
              double dt_s) noexcept;
  /// One step of vehicle i of a fleet: the leader is the shared L, shifted here by d_i; the
  /// other vehicles are obstacles after `obstacles` (together at most max_obstacles; those beyond
  /// are ignored and counted). RT-safe.
  Status step(const TrajectorySample& leader, const VehicleSample& vehicle, std::span<const ObstacleState> obstacles,
              const Fleet& fleet, double dt_s) noexcept;
  /// Another vehicle as an obstacle of this generator's field (see the header). RT-safe.
  [[nodiscard]] ObstacleState vehicle_obstacle(const FleetMember& m) const noexcept;
  /// V_ob (14) at p for a given leader (step evaluates it at the reference; tests and plots
  /// anywhere). RT-safe; `g_out`, when not empty, receives g_m per obstacle (up to its size).
  [[nodiscard]] Eigen::Vector3d field(const Eigen::Vector3d& p_W_m, const TrajectorySample& leader,
                                      std::span<const ObstacleState> obstacles, std::span<double> g_out = {}) const noexcept;

  [[nodiscard]] const LfcOutput& output() const noexcept { return state_.output; }
  [[nodiscard]] const LfcState& state() const noexcept { return state_; }
  /// g_m of each obstacle at the last step (first min(count, max_obstacles) entries valid).
  [[nodiscard]] std::span<const double> field_strengths() const noexcept {
    return {strengths_.data(), last_count_};
  }
  [[nodiscard]] const LfcConfig& config() const noexcept { return config_; }
  /// body radius + margin: the distance from any obstacle surface the reference keeps.
  [[nodiscard]] double keep_out_m() const noexcept { return keep_out_m_; }

 private:
  /// Applies the keep-out barrier of every obstacle to the rate u at r. RT-safe.
  /// `fallback` is the normal where an obstacle's is not defined (r on its axis or centre).
  Eigen::Vector3d barrier(const Eigen::Vector3d& r, Eigen::Vector3d u, std::span<const ObstacleState> obstacles,
                          const Eigen::Vector3d& fallback) noexcept;

  Status step_on(const TrajectorySample& leader, const VehicleSample& vehicle, std::span<const ObstacleState> obstacles,
                 std::size_t ignored, const Eigen::Vector3d& formation_term, double dt_s) noexcept;

  LfcConfig config_;
  double keep_out_m_ = 0.0;
  LfcState state_;
  std::vector<double> strengths_;
  std::size_t last_count_ = 0;
  std::vector<ObstacleState> combined_;  ///< a fleet's obstacles and vehicles (max_obstacles)
  /// The barrier's constraints n . u >= b of one step, with their multipliers (sized at
  /// construction by max_obstacles).
  struct Constraint {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    double b = 0.0;
    double lambda = 0.0;
  };
  std::vector<Constraint> constraints_;
};

}  // namespace lfc::guidance
