#pragma once
// lfc::control::SaturatedPid3: a per-axis PID whose P, I and D terms and whose sum are each
// saturated (the "saturated PID" of the paper's inner layers), with anti-windup.
//
//   u = sat_out( sat_p(kp e) + sat_i(ki int e) + sat_d(kd de/dt) )
// Anti-windup: the integral is clamped so |ki int e| <= i_limit, and an axis does not integrate
// while its output is saturated in the direction the error pushes, while |e| > i_zone (the
// integrator is for the small steady offsets, not for the transients of a large step), or while
// the caller freezes it (e.g. the tilt limit was active downstream at the previous update).
//
// Threading: one owner; update() is RT-safe. Inputs are assumed finite (callers check them).

#include "lfc/common/config.hpp"
#include "lfc/model/check.hpp"

#include <Eigen/Core>

#include <string>

namespace lfc::control {

struct PidConfig {
  Eigen::Vector3d kp = Eigen::Vector3d::Zero();
  Eigen::Vector3d ki = Eigen::Vector3d::Zero();
  Eigen::Vector3d kd = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_limit = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d i_limit = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d d_limit = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d out_limit = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d i_zone = Eigen::Vector3d::Constant(1e9);  ///< integrate only while |e| <= i_zone

  /// Keys kp, ki, kd (required) and p_limit, i_limit, d_limit, out_limit, i_zone (optional),
  /// each [x, y, z].
  static PidConfig from_section(const config::Section& s, double max_gain, double max_limit);
  void validate(const Checker& c, double max_gain, double max_limit) const;
};

/// Loggable terms of the last update.
struct PidState {
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();  ///< int e dt, per axis
  Eigen::Vector3d p_term = Eigen::Vector3d::Zero();
  Eigen::Vector3d i_term = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_term = Eigen::Vector3d::Zero();
  Eigen::Vector3d output = Eigen::Vector3d::Zero();
  Eigen::Vector3d saturated = Eigen::Vector3d::Zero();  ///< 1 where the output limit was active
};

class SaturatedPid3 {
 public:
  explicit SaturatedPid3(const PidConfig& config) : config_(config) {}

  /// error, error_rate in the loop's units; freeze(i) != 0 stops axis i integrating. RT-safe.
  const Eigen::Vector3d& update(const Eigen::Vector3d& error, const Eigen::Vector3d& error_rate, double dt_s,
                                const Eigen::Vector3d& freeze = Eigen::Vector3d::Zero()) noexcept;
  void reset() noexcept { state_ = PidState{}; }
  [[nodiscard]] const PidState& state() const noexcept { return state_; }
  [[nodiscard]] const PidConfig& config() const noexcept { return config_; }

 private:
  PidConfig config_;
  PidState state_;
};

}  // namespace lfc::control
