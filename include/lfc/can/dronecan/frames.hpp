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

namespace lfc::dronecan {

/// Quaternions as (x, y, z, w), the ahrs.Solution order; Hamilton product.
using QuatXyzw = std::array<double, 4>;

QuatXyzw quat_ned_frd_to_enu_flu(const QuatXyzw& q_NED_FRD) noexcept;
std::array<double, 3> vec_frd_to_flu(const std::array<double, 3>& v_FRD) noexcept;

/// Builds the wire message from lfc's ENU/FLU Z-Y-X Euler setpoint. `yaw_mode` is
/// AttitudeSetpoint::kYawModeAngle (yaw_ENU_rad) or kYawModeRate (yaw rate about z up, rad/s).
/// `thrust` is the collective thrust as a fraction 0..1 of the maximum (clamped).
AttitudeSetpoint attitude_setpoint_from_enu_flu(bool armed, double roll_rad, double pitch_rad, double yaw_or_rate,
                                                std::uint8_t yaw_mode, double thrust) noexcept;

}  // namespace lfc::dronecan
