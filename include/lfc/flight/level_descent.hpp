#pragma once
// lfc::flight::LevelDescent: the thrust for a blind, level descent when mocap is gone.
//
// Without position feedback the vehicle keeps its attitude level and descends on the last
// hover-thrust estimate. Thrust and air drag set the vertical acceleration, so the descent speed
// is dead-reckoned from the commanded thrust: a_z = (T - T_hover - k v_z) / m (k: the vehicle's
// linear drag), starting from the last known vertical velocity, and T steers that estimate to
// -descent_speed_mps. Without the drag term the estimate would sink at the target while the
// vehicle slowed down, and the time-to-ground estimate would stop the motors in the air. When the hover
// estimate is right the real vehicle follows the estimate; the thrust stays within
// [min_thrust_ratio, max_thrust_ratio] of the hover estimate whatever happens.
//
// Units: N, kg, m/s, s. Threading: owned by one thread; start() and step() are RT-safe.
// The constructor validates the Config and throws std::invalid_argument; not RT-safe.

#include "lfc/common/config.hpp"

#include <array>

namespace lfc::flight {

class LevelDescent {
 public:
  struct Config {
    double mass_kg = 0.249;
    double descent_speed_mps = 0.3;  ///< target sink rate (positive down)
    double speed_gain_per_s = 2.0;   ///< first-order convergence of the sink rate
    double min_thrust_ratio = 0.8;   ///< of the hover estimate
    double max_thrust_ratio = 1.1;
    double linear_drag_N_per_mps = 0.0;  ///< the vehicle's translational drag k (force -k v)

    /// The one (key, range) table of the keys of lfcd.yaml's flight.blind_descent, read by the
    /// loader and checked by the constructor. mass_kg, descent_speed_mps and the drag come from
    /// the vehicle and flight::Config, which check them.
    static const std::array<config::NumberKey<Config>, 3>& number_keys();
  };

  explicit LevelDescent(const Config& config);

  /// Starts from the last known vertical velocity (W, z up) and hover thrust. RT-safe.
  void start(double vel_z_W_mps, double hover_thrust_N) noexcept;
  /// One step: returns the collective thrust to command for the next dt_s. RT-safe.
  double step(double dt_s) noexcept;

  [[nodiscard]] double estimated_vel_z_W_mps() const noexcept { return vel_z_est_W_mps_; }
  [[nodiscard]] double hover_thrust_N() const noexcept { return hover_thrust_N_; }

 private:
  Config cfg_;
  double vel_z_est_W_mps_ = 0.0;
  double hover_thrust_N_ = 0.0;
};

}  // namespace lfc::flight
