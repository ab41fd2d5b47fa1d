#include "lfc/control/saturated_pid.hpp"

#include <algorithm>
#include <cmath>

namespace lfc::control {

PidConfig PidConfig::from_section(const config::Section& s, double max_gain, double max_limit) {
  PidConfig c;
  c.kp = read_vector3(s, "kp");
  c.ki = read_vector3(s, "ki");
  c.kd = read_vector3(s, "kd");
  c.p_limit = read_vector3(s, "p_limit", c.p_limit);
  c.i_limit = read_vector3(s, "i_limit", c.i_limit);
  c.d_limit = read_vector3(s, "d_limit", c.d_limit);
  c.out_limit = read_vector3(s, "out_limit", c.out_limit);
  c.i_zone = read_vector3(s, "i_zone", c.i_zone);
  c.validate(Checker(s), max_gain, max_limit);
  return c;
}

void PidConfig::validate(const Checker& c, double max_gain, double max_limit) const {
  c.range("kp", kp, 0.0, max_gain);
  c.range("ki", ki, 0.0, max_gain);
  c.range("kd", kd, 0.0, max_gain);
  c.range("p_limit", p_limit, 0.0, 1e9);
  c.range("i_limit", i_limit, 0.0, 1e9);
  c.range("d_limit", d_limit, 0.0, 1e9);
  c.range("out_limit", out_limit, 1e-6, std::max(max_limit, 1e-6));
  c.range("i_zone", i_zone, 0.0, 1e9);
}

const Eigen::Vector3d& SaturatedPid3::update(const Eigen::Vector3d& error, const Eigen::Vector3d& error_rate,
                                             double dt_s, const Eigen::Vector3d& freeze) noexcept {
  for (int i = 0; i < 3; ++i) {
    const double p = std::clamp(config_.kp[i] * error[i], -config_.p_limit[i], config_.p_limit[i]);
    const double d = std::clamp(config_.kd[i] * error_rate[i], -config_.d_limit[i], config_.d_limit[i]);
    double integral = state_.integral[i];
    if (freeze[i] == 0.0 && std::abs(error[i]) <= config_.i_zone[i]) integral += error[i] * dt_s;
    if (config_.ki[i] > 0.0) {
      const double bound = config_.i_limit[i] / config_.ki[i];
      integral = std::clamp(integral, -bound, bound);
    } else {
      integral = 0.0;
    }
    const double i_term = config_.ki[i] * integral;
    const double raw = p + i_term + d;
    const double out = std::clamp(raw, -config_.out_limit[i], config_.out_limit[i]);
    const bool sat = out != raw;
    // Anti-windup: keep the old integral when the output is pinned in the error's direction.
    const bool winding = sat && ((raw > 0.0) == (error[i] > 0.0));
    if (!winding) state_.integral[i] = integral;
    state_.p_term[i] = p;
    state_.i_term[i] = config_.ki[i] * state_.integral[i];
    state_.d_term[i] = d;
    state_.output[i] = out;
    state_.saturated[i] = sat ? 1.0 : 0.0;
  }
  return state_.output;
}

}  // namespace lfc::control
