#include "lfc/can/dronecan/frames.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lfc::dronecan {
namespace {

QuatXyzw mul(const QuatXyzw& a, const QuatXyzw& b) noexcept {
  const double ax = a[0], ay = a[1], az = a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  return {aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
          aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz};
}

double wrap_pi(double a) noexcept {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

QuatXyzw quat_ned_frd_to_enu_flu(const QuatXyzw& q_NED_FRD) noexcept {
  const double s = std::numbers::sqrt2 / 2.0;
  const QuatXyzw q_ENU_NED{s, s, 0.0, 0.0};
  const QuatXyzw q_FRD_FLU{1.0, 0.0, 0.0, 0.0};
  QuatXyzw q = mul(mul(q_ENU_NED, q_NED_FRD), q_FRD_FLU);
  if (q[3] < 0.0) {
    for (double& c : q) c = -c;
  }
  return q;
}

std::array<double, 3> vec_frd_to_flu(const std::array<double, 3>& v_FRD) noexcept {
  return {v_FRD[0], -v_FRD[1], -v_FRD[2]};
}

AttitudeSetpoint attitude_setpoint_from_enu_flu(bool armed, double roll_rad, double pitch_rad, double yaw_or_rate,
                                                std::uint8_t yaw_mode, double thrust) noexcept {
  AttitudeSetpoint sp;
  sp.armed = armed;
  sp.yaw_mode = yaw_mode == AttitudeSetpoint::kYawModeRate ? AttitudeSetpoint::kYawModeRate
                                                             : AttitudeSetpoint::kYawModeAngle;
  sp.roll = static_cast<float>(roll_rad);
  sp.pitch = static_cast<float>(-pitch_rad);
  sp.yaw = sp.yaw_mode == AttitudeSetpoint::kYawModeRate
               ? static_cast<float>(-yaw_or_rate)
               : static_cast<float>(wrap_pi(std::numbers::pi / 2.0 - yaw_or_rate));
  sp.thrust = std::isfinite(thrust) ? static_cast<float>(std::clamp(thrust, 0.0, 1.0)) : 0.0F;
  if (!armed) sp.thrust = 0.0F;
  return sp;
}

}  // namespace lfc::dronecan
