// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/se3.hpp"

#include <cmath>

namespace edgepose::est {

namespace {
// Left Jacobian of SO(3) (Barfoot Eq. 7.77); series near zero.
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d K = hat(phi);
  if (theta < 1e-9) return Eigen::Matrix3d::Identity() + 0.5 * K;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * K + (theta - std::sin(theta)) / (t2 * theta) * K * K;
}
}  // namespace

Eigen::Isometry3d se3_exp(const Vector6d& xi) noexcept {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const double theta = phi.norm();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = theta < 1e-12 ? Eigen::Matrix3d::Identity() + hat(phi)
                             : Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
  T.translation() = so3_left_jacobian(phi) * rho;
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) noexcept {
  const Eigen::AngleAxisd aa(T.rotation());
  const Eigen::Vector3d phi = aa.axis() * aa.angle();
  Vector6d xi;
  xi.head<3>() = so3_left_jacobian(phi).inverse() * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

}  // namespace edgepose::est
