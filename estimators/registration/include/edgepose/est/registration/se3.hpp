// SPDX-License-Identifier: Apache-2.0
/// SE(3) helpers for Gauss-Newton: the exponential and logarithm of a twist [rho; phi]
/// (translation part first), after Barfoot, "State Estimation for Robotics", Sec. 7.1.
#pragma once

#include <Eigen/Geometry>

namespace edgepose::est {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Skew-symmetric matrix: hat(a) * b = a x b.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

/// exp([rho; phi]^) (Barfoot Eq. 7.83): rotation by phi, translation J(phi) * rho.
Eigen::Isometry3d se3_exp(const Vector6d& xi) noexcept;

/// Inverse of se3_exp (Barfoot Eq. 7.84).
Vector6d se3_log(const Eigen::Isometry3d& T) noexcept;

}  // namespace edgepose::est
