// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/degeneracy.hpp"

#include <Eigen/Eigenvalues>

namespace edgepose::est {

Degeneracy analyse_degeneracy(const Matrix6d& H, std::size_t n, double threshold) noexcept {
  Degeneracy d;
  if (n == 0) {
    d.degenerate_count = 6;
    d.projection.setZero();
    return d;
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H / static_cast<double>(n));
  d.eigenvalues = eig.eigenvalues();
  d.eigenvectors = eig.eigenvectors();
  Matrix6d keep = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (d.eigenvalues(i) < threshold) {
      ++d.degenerate_count;
    } else {
      keep(i, i) = 1.0;
    }
  }
  d.projection = d.eigenvectors * keep * d.eigenvectors.transpose();
  return d;
}

std::uint8_t degenerate_axes(const Degeneracy& d, const Eigen::Matrix3d& R_world_body) noexcept {
  std::uint8_t bits = 0;
  for (int i = 0; i < d.degenerate_count; ++i) {
    const Vector6d v = d.eigenvectors.col(i);  // ascending order: the degenerate ones come first
    // Split into its translation and rotation parts, in the body frame; mark the dominant axis.
    const Eigen::Vector3d t = R_world_body.transpose() * v.head<3>();
    const Eigen::Vector3d r = R_world_body.transpose() * v.tail<3>();
    int axis = 0;
    if (t.squaredNorm() >= r.squaredNorm()) {
      t.cwiseAbs().maxCoeff(&axis);
      bits |= static_cast<std::uint8_t>(1U << axis);
    } else {
      r.cwiseAbs().maxCoeff(&axis);
      bits |= static_cast<std::uint8_t>(1U << (3 + axis));
    }
  }
  return bits;
}

}  // namespace edgepose::est
