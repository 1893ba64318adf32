// Shared by the tests/coupling suites: the rotation matrix of a quaternion written out by hand,
// independent of Eigen's conversion (the reference the stem-particle kinematics are checked
// against).
#pragma once

#include <Eigen/Geometry>

namespace kelp::coupling::test {

inline Eigen::Matrix3d rotation_by_hand(const Eigen::Quaterniond& q0) {
  const Eigen::Quaterniond q = q0.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

}  // namespace kelp::coupling::test
