#pragma once
// Frame conversions at the DroneCAN boundary. DroneCAN nodes (flight controllers, AHRS) use
// a NED world and an FRD body; lfc uses ENU / FLU inside. Pure, RT-safe.
//
//   q_ENU_FLU = q_ENU_NED * q_NED_FRD * q_FRD_FLU, with q_ENU_NED = (x,y,z,w) = (s, s, 0, 0),
//   s = 1/sqrt(2) (180 deg about the bisector of north and east) and q_FRD_FLU = (1, 0, 0, 0)
//   (180 deg about x). Body vectors: FLU = (x, -y, -z) of FRD. Z-Y-X Euler angles:
//   roll_FRD = roll_FLU, pitch_FRD = -pitch_FLU, yaw_NED = pi/2 - yaw_ENU; a yaw rate about
//   body z changes sign.

#include <array>
#include <cstdint>

#include "lfc/can/dronecan/messages.hpp"
#include "lfc/common/values.hpp"

namespace lfc::dronecan {

/// The frame map on lfc's quaternion order (w, x, y, z), sign chosen with w >= 0. It is its own
/// inverse (both factors are half turns), so it also takes ENU/FLU to NED/FRD.
Quat quat_ned_frd_to_enu_flu(const Quat& q_NED_FRD) noexcept;

/// The attitude an ahrs.Solution carries (NED/FRD, x y z w on the wire) as lfc's q_WB (ENU/FLU,
/// w x y z): the one place the wire order is read.
Quat attitude_enu_flu(const AhrsSolution& m) noexcept;

/// Writes lfc's q_WB (ENU/FLU, w x y z) into m.orientation_xyzw as NED/FRD, wire order.
void set_attitude_ned_frd(AhrsSolution& m, const Quat& q_WB) noexcept;
std::array<double, 3> vec_frd_to_flu(const std::array<double, 3>& v_FRD) noexcept;

/// Builds the wire message from lfc's ENU/FLU Z-Y-X Euler setpoint. `yaw_mode` is
/// AttitudeSetpoint::kYawModeAngle (yaw_ENU_rad) or kYawModeRate (yaw rate about z up, rad/s).
/// `thrust` is the collective thrust as a fraction 0..1 of the maximum (clamped).
AttitudeSetpoint attitude_setpoint_from_enu_flu(bool armed, double roll_rad, double pitch_rad, double yaw_or_rate,
                                                std::uint8_t yaw_mode, double thrust) noexcept;

}  // namespace lfc::dronecan
