#pragma once
// Where the math meets the values: lfc's value forms (values.hpp) to Eigen and back. The math
// (control, guidance, filters) works in Eigen; what crosses threads and processes does not.
// Pure, RT-safe.

#include "lfc/common/values.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lfc {

inline Eigen::Vector3d eig(const Vec3& a) noexcept { return {a[0], a[1], a[2]}; }
inline Vec3 arr(const Eigen::Vector3d& v) noexcept { return {v.x(), v.y(), v.z()}; }
inline Eigen::Quaterniond eigq(const Quat& q) noexcept { return {q[0], q[1], q[2], q[3]}; }
inline Quat arrq(const Eigen::Quaterniond& q) noexcept { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace lfc
