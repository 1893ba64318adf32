// Small SO(3) helpers for the chain: skew matrices, the rotation-vector (log) map of a
// quaternion and the inverse left Jacobian of SO(3), which makes joint spring torques the
// exact gradient of the spring energy 1/2 theta^T K theta.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kelp::mb {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Rotation vector theta (axis * angle, |theta| <= pi) of a quaternion of any positive norm.
inline Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double w = q.w();
  const double s = v.norm();
  if (s < 1e-300)
    return Eigen::Vector3d::Zero();
  // Shortest rotation: q and -q are the same rotation.
  const double angle = 2.0 * std::atan2(s, std::abs(w));
  const double sign = w < 0.0 ? -1.0 : 1.0;
  return (sign * angle / s) * v;
}

// Inverse of the left Jacobian of SO(3): d(theta) = J_l^{-1}(theta) d(psi) for a small
// rotation d(psi) applied on the left, exp([theta + d theta]) = exp([d psi]) exp([theta]).
inline Eigen::Matrix3d inverse_left_jacobian(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const Eigen::Matrix3d t = skew(theta);
  double c;  // coefficient of [theta]^2: 1/a^2 - (1 + cos a) / (2 a sin a)
  if (a < 1e-4) {
    c = 1.0 / 12.0 + a * a / 720.0;
  } else {
    c = 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
  }
  return Eigen::Matrix3d::Identity() - 0.5 * t + c * t * t;
}

// Quaternion product (0, w) * q as a 4-vector (w, x, y, z), without normalisation.
inline Eigen::Vector4d omega_times_quaternion(const Eigen::Vector3d& w, const Eigen::Vector4d& q) {
  // (0, w) (q0, qv) = (-w.qv, q0 w + w x qv)
  const Eigen::Vector3d qv = q.tail<3>();
  Eigen::Vector4d out;
  out[0] = -w.dot(qv);
  out.tail<3>() = q[0] * w + w.cross(qv);
  return out;
}

inline Eigen::Quaterniond to_quaternion(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

inline Eigen::Vector4d to_wxyz(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

}  // namespace kelp::mb
