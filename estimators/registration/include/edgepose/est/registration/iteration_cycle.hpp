// SPDX-License-Identifier: Apache-2.0
/// IterationCycle: notices when an iterative registration has come back to a pose it held a
/// few steps ago. Correspondences that flip with each step (a nearest neighbour that changes
/// as the pose moves by a millimetre) can send ICP round a cycle of two to five poses until
/// its iteration limit: on 300 simulated tunnel sweeps 47 of 437 registrations did, a third
/// of all iterations. Fixed memory.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "edgepose/est/registration/se3.hpp"

namespace edgepose::est {

class IterationCycle {
 public:
  static constexpr int kMemory = 8;  ///< the longest cycle looked for (5 seen)

  /// Poses closer than `tolerance` (norm of the se(3) log of their difference, m and rad) are
  /// the same pose.
  IterationCycle(const Eigen::Isometry3d& start, double tolerance) noexcept;

  /// Records the estimate after one more step. Returns the cycle's length L >= 2 when it is
  /// within tolerance of the estimate L steps ago, else 0.
  int add(const Eigen::Isometry3d& estimate) noexcept;
  /// After add() returned L: the mean of the L poses on the cycle (in the tangent space at the
  /// last estimate).
  Eigen::Isometry3d mean(int period) const noexcept;

 private:
  const Eigen::Isometry3d& back(int steps) const noexcept;  ///< the estimate `steps` steps ago
  std::array<Eigen::Isometry3d, kMemory + 1> visited_;
  int steps_ = 0;
  double tolerance_;
};

}  // namespace edgepose::est
