#include "lfc/flight/level_descent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lfc::flight {

namespace {
void require(bool ok, const char* field, const char* why) {
  if (!ok) throw std::invalid_argument(std::string("LevelDescent::Config.") + field + ": " + why);
}
}  // namespace

const std::array<config::NumberKey<LevelDescent::Config>, 3>& LevelDescent::Config::number_keys() {
  using config::Range;
  static const std::array<config::NumberKey<Config>, 3> keys{{
      {"speed_gain_per_s", &Config::speed_gain_per_s, Range{0.1, 20}},
      {"min_thrust_ratio", &Config::min_thrust_ratio, Range{0.5, 0.99}},
      {"max_thrust_ratio", &Config::max_thrust_ratio, Range{1.01, 1.5}},
  }};
  return keys;
}

LevelDescent::LevelDescent(const Config& config) : cfg_(config) {
  require(std::isfinite(cfg_.mass_kg) && cfg_.mass_kg > 0.0, "mass_kg", "must be > 0");
  require(std::isfinite(cfg_.descent_speed_mps) && cfg_.descent_speed_mps > 0.0, "descent_speed_mps", "must be > 0");
  require(std::isfinite(cfg_.linear_drag_N_per_mps) && cfg_.linear_drag_N_per_mps >= 0.0, "linear_drag_N_per_mps",
          "must be >= 0");
  try {
    config::check_numbers(cfg_, Config::number_keys());
  } catch (const config::KeyError& e) {
    throw std::invalid_argument(std::string("LevelDescent::Config.") + e.what());
  }
}

void LevelDescent::start(double vel_z_W_mps, double hover_thrust_N) noexcept {
  vel_z_est_W_mps_ = std::isfinite(vel_z_W_mps) ? vel_z_W_mps : 0.0;
  // A broken estimate must not zero the thrust: fall back to weight.
  hover_thrust_N_ = (std::isfinite(hover_thrust_N) && hover_thrust_N > 0.0) ? hover_thrust_N
                                                                             : cfg_.mass_kg * 9.81;
}

double LevelDescent::step(double dt_s) noexcept {
  if (!std::isfinite(dt_s) || dt_s < 0.0) dt_s = 0.0;
  dt_s = std::min(dt_s, 0.1);
  const double accel_cmd = cfg_.speed_gain_per_s * (-cfg_.descent_speed_mps - vel_z_est_W_mps_);
  // Air drag (-k v) pushes back against the sink: thrust it away, and model it in the estimate,
  // else the estimate sinks at the target while the vehicle slows down.
  const double drag_N = -cfg_.linear_drag_N_per_mps * vel_z_est_W_mps_;
  const double thrust = std::clamp(hover_thrust_N_ + cfg_.mass_kg * accel_cmd - drag_N,
                                   cfg_.min_thrust_ratio * hover_thrust_N_,
                                   cfg_.max_thrust_ratio * hover_thrust_N_);
  vel_z_est_W_mps_ += (thrust - hover_thrust_N_ + drag_N) / cfg_.mass_kg * dt_s;
  return thrust;
}

}  // namespace lfc::flight
