// SPDX-License-Identifier: Apache-2.0
/// Degeneracy of a Gauss-Newton problem from the eigenvalues of its Hessian, and the solution
/// remapping that keeps the prior along unconstrained directions (Zhang, Kaess, Singh,
/// "On degeneracy of optimization-based state estimation problems", ICRA 2016, Sec. IV).
#pragma once

#include <cstdint>

#include "edgepose/est/registration/se3.hpp"

namespace edgepose::est {

struct Degeneracy {
  /// Of H / correspondences, ascending; a probed direction (IcpConfig::probe_below) has its
  /// probed value instead, and the degenerate ones come first.
  Vector6d eigenvalues = Vector6d::Zero();
  Matrix6d eigenvectors = Matrix6d::Identity();
  int degenerate_count = 0;  ///< eigenvalues below the threshold
  /// Of those, the last ones: directions the constraint matrix called constrained and a
  /// probe of the cost did not (constraint_probe.hpp, IcpConfig::probe_below).
  int probed_count = 0;
  /// Projects a Gauss-Newton step onto the well-constrained eigenvectors (Zhang Eq. 8-9):
  /// along the others the step is zero, so the estimate stays at its prior there.
  Matrix6d projection = Matrix6d::Identity();
};

/// `H` is the Gauss-Newton Hessian of `n` correspondences in [t (m); r (rad)] coordinates;
/// eigenvalues of H/n below `threshold` are degenerate. Never allocates.
Degeneracy analyse_degeneracy(const Matrix6d& H, std::size_t n, double threshold) noexcept;

/// Whether a unit [t (m); r (rad)] direction is mostly a translation: the probe, the prior's
/// gate and the held direction act on positions only.
inline bool mostly_translation(const Vector6d& v) noexcept { return v.head<3>().squaredNorm() >= 0.5; }

/// Axes of a body frame (rotation R_world_body) that a degenerate eigenvector mostly points
/// along, as PoseMsg::degenerate_axes bits [tx ty tz rx ry rz].
std::uint8_t degenerate_axes(const Degeneracy& d, const Eigen::Matrix3d& R_world_body) noexcept;

}  // namespace edgepose::est
