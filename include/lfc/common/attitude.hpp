#pragma once
// Z-Y-X (yaw, pitch, roll) Euler angles of a body-to-world rotation: the one formula, for every
// place that shows or sends an attitude as angles (the position controller's output, lfcd's
// setpoint and CSV, lfc-scenario's CSV). R_WB = Rz(yaw) Ry(pitch) Rx(roll); pitch in
// [-pi/2, pi/2]. In lfc's frames (W ENU, B FLU) a positive pitch tilts the thrust toward +x.
// Pure, RT-safe.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace lfc {

struct EulerZyx {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

[[nodiscard]] inline EulerZyx euler_zyx(const Eigen::Matrix3d& R_WB) noexcept {
  return {std::atan2(R_WB(2, 1), R_WB(2, 2)), std::asin(std::clamp(-R_WB(2, 0), -1.0, 1.0)),
          std::atan2(R_WB(1, 0), R_WB(0, 0))};
}

[[nodiscard]] inline EulerZyx euler_zyx(const Eigen::Quaterniond& q_WB) noexcept {
  return euler_zyx(q_WB.toRotationMatrix());
}

}  // namespace lfc
