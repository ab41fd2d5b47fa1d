#include "lfc/can/dronecan/frames.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lfc::dronecan {
namespace {

Quat mul(const Quat& a, const Quat& b) noexcept {
  const double aw = a[0], ax = a[1], ay = a[2], az = a[3];
  const double bw = b[0], bx = b[1], by = b[2], bz = b[3];
  return {aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
          aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw};
}

double wrap_pi(double a) noexcept {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

Quat quat_ned_frd_to_enu_flu(const Quat& q_NED_FRD) noexcept {
  const double s = std::numbers::sqrt2 / 2.0;
  const Quat q_ENU_NED{0.0, s, s, 0.0};   // half turn about the bisector of north and east
  const Quat q_FRD_FLU{0.0, 1.0, 0.0, 0.0};  // half turn about x
  Quat q = mul(mul(q_ENU_NED, q_NED_FRD), q_FRD_FLU);
  if (q[0] < 0.0) {
    for (double& c : q) c = -c;
  }
  return q;
}

Quat attitude_enu_flu(const AhrsSolution& m) noexcept {
  const auto& o = m.orientation_xyzw;
  return quat_ned_frd_to_enu_flu({o[3], o[0], o[1], o[2]});
}

void set_attitude_ned_frd(AhrsSolution& m, const Quat& q_WB) noexcept {
  const Quat q = quat_ned_frd_to_enu_flu(q_WB);
  m.orientation_xyzw = {static_cast<float>(q[1]), static_cast<float>(q[2]), static_cast<float>(q[3]),
                        static_cast<float>(q[0])};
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
