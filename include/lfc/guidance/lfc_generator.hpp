#pragma once
// lfc::guidance::LfcGenerator: the obstacle-aware leader-follower-consensus reference generator
// (paper eqs. (11)-(15)), the topmost layer: it turns the virtual leader (ideal reference) and
// the obstacles into the reference r that the position controller follows.
//
// As implemented (per axis, gains are diagonal; docs/guidance.md maps each term to the paper):
//   leader L (ideal reference), vehicle p, generator output r (the LFC reference)
//   e_i = r - p            vehicle tracking error;  e_j = 0 (the virtual leader tracks ideally)
//   E   = e_j - e_i = p - r,  dE/dt = v - dr/dt                                          (11)
//   ê'  = (v_L + V_ob) - dr/dt   (the rate of the agent's reference, not the measured v) (13)
//   dr/dt = K_S v_L + K_CL (L - r) + K_ob ê' + K_P E + K_D dE/dt                         (12)
//         solved for dr/dt, which appears on both sides:
//   dr/dt = [K_S v_L + K_CL (L - r) + K_ob (v_L + V_ob) + K_P E + K_D v] / (1 + K_ob + K_D)
//   then |dr/dt| <= max_ref_speed. (With the measured v in (13) the sampled loop has the factor
//   -(K_ob - K_D)/(1 + K_D) on the previous rate and diverges for K_ob > 1 + 2 K_D when the
//   vehicle follows closely; docs/guidance.md.)
//   V_ob(p) = sum_m a (.) g_m(p) (n_m(p) + lambda_m(p) l_m)                               (14)
//   g_m(p)  = exp(-|D_m(p)|^2 / (2 c_m^2)), D_m = p minus the nearest point of obstacle m's
//             shape, c_m = (zone_radius - radius) / zone_sigmas; smoothly cut to 0 beyond
//             cutoff_sigmas                                                                (15)
//   n_m     = radial direction away from the obstacle axis/centre, d / sqrt(|d|^2 + core^2)
//   l_m     = z x w_m: horizontal, perpendicular to the obstacle's approach direction w_m
//             (obstacle velocity relative to the leader; for a slow one, the direction from
//             the obstacle to the leader; for a leader on the obstacle, +x)
//   lambda_m = lateral_gain * clamp((d . l_m + tie_break) / lateral_ramp, -1, 1)
// The lateral term makes the vehicle pass on the side it is already on, and the tie_break
// offset picks the +l side when it is exactly on the line of approach or at the centre, where
// the radial term alone is degenerate. V_ob is continuous in p everywhere.
// r is integrated with explicit Euler at the caller's dt_s; r starts at the vehicle position
// (first step or reset()). The acceleration feed-forward passed on is the leader's.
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

#include <cstddef>
#include <span>
#include <vector>

namespace lfc::guidance {

/// Defaults equal config/gains/default.yaml (the tuned set, docs/guidance.md).
struct LfcConfig {
  Eigen::Vector3d k_s = Eigen::Vector3d::Ones();
  Eigen::Vector3d k_cl = Eigen::Vector3d::Constant(2.5);
  Eigen::Vector3d k_ob = Eigen::Vector3d::Constant(4.0);
  Eigen::Vector3d k_p = Eigen::Vector3d::Constant(0.2);
  Eigen::Vector3d k_d = Eigen::Vector3d::Constant(0.1);
  Eigen::Vector3d field_amplitude_mps{6.0, 6.0, 0.0};  ///< a_x, a_y, a_z of (15)
  double zone_sigmas = 2.25;
  double cutoff_sigmas = 4.0;
  double lateral_gain = 1.5;
  double lateral_ramp_m = 0.2;
  double tie_break_m = 0.05;
  double core_m = 0.05;
  double min_relative_speed_mps = 0.02;
  double max_ref_speed_mps = 3.0;
  std::size_t max_obstacles = 1024;

  /// YAML `lfc:` section, keys as the member names, each optional (default above). Throws ConfigError.
  static LfcConfig from_section(const config::Section& s);
  void validate(const Checker& c) const;
};

struct VehicleSample {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();
};

struct LfcOutput {
  Eigen::Vector3d pos_W_m = Eigen::Vector3d::Zero();     ///< r, the reference for the position loop
  Eigen::Vector3d vel_W_mps = Eigen::Vector3d::Zero();   ///< dr/dt
  Eigen::Vector3d acc_W_mps2 = Eigen::Vector3d::Zero();  ///< feed-forward (the leader's)
};

/// Loggable terms of the last step.
struct LfcState {
  LfcOutput output;
  Eigen::Vector3d v_ob_W_mps = Eigen::Vector3d::Zero();   ///< V_ob at the vehicle
  Eigen::Vector3d e_hat_dot_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d consensus_E_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d closed_loop_error_m = Eigen::Vector3d::Zero();  ///< L - r
  double max_field = 0.0;             ///< max over obstacles of g_m at the vehicle
  std::size_t active_obstacles = 0;   ///< obstacles with g_m > 0
  std::size_t obstacles_ignored = 0;  ///< beyond max_obstacles
  bool initialized = false;
};

class LfcGenerator {
 public:
  /// Throws ConfigError on a bad config. Allocates the per-obstacle log storage.
  explicit LfcGenerator(const LfcConfig& config);

  /// Starts r at ref_pos_W_m with zero rate (engage, or re-engage after a failsafe). RT-safe.
  void reset(const Eigen::Vector3d& ref_pos_W_m) noexcept;
  /// One step of (12). dt_s in (0, 0.5]. RT-safe.
  Status step(const TrajectorySample& leader, const VehicleSample& vehicle, std::span<const ObstacleState> obstacles,
              double dt_s) noexcept;
  /// V_ob (14) at p for a given leader (used by step, tests and plots). RT-safe; `g_out`, when
  /// not empty, receives g_m per obstacle (up to its size).
  [[nodiscard]] Eigen::Vector3d field(const Eigen::Vector3d& p_W_m, const TrajectorySample& leader,
                                      std::span<const ObstacleState> obstacles, std::span<double> g_out = {}) const noexcept;

  [[nodiscard]] const LfcOutput& output() const noexcept { return state_.output; }
  [[nodiscard]] const LfcState& state() const noexcept { return state_; }
  /// g_m of each obstacle at the last step (first min(count, max_obstacles) entries valid).
  [[nodiscard]] std::span<const double> field_strengths() const noexcept {
    return {strengths_.data(), last_count_};
  }
  [[nodiscard]] const LfcConfig& config() const noexcept { return config_; }

 private:
  LfcConfig config_;
  LfcState state_;
  std::vector<double> strengths_;
  std::size_t last_count_ = 0;
};

}  // namespace lfc::guidance
