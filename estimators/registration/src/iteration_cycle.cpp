// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/iteration_cycle.hpp"

#include <algorithm>

namespace edgepose::est {

namespace {
constexpr std::size_t kSlots = IterationCycle::kMemory + 1;
}  // namespace

IterationCycle::IterationCycle(const Eigen::Isometry3d& start, double tolerance) noexcept : tolerance_(tolerance) {
  visited_[0] = start;
}

const Eigen::Isometry3d& IterationCycle::back(int steps) const noexcept {
  return visited_[static_cast<std::size_t>(steps_ - steps) % kSlots];
}

int IterationCycle::add(const Eigen::Isometry3d& estimate) noexcept {
  ++steps_;
  visited_[static_cast<std::size_t>(steps_) % kSlots] = estimate;
  for (int period = 2; period <= std::min(steps_, kMemory); ++period) {
    if (se3_log(estimate * back(period).inverse()).norm() < tolerance_) return period;
  }
  return 0;
}

Eigen::Isometry3d IterationCycle::mean(int period) const noexcept {
  const Eigen::Isometry3d& last = back(0);
  Vector6d sum = Vector6d::Zero();
  for (int k = 0; k < period; ++k) sum += se3_log(back(k) * last.inverse());
  return se3_exp(sum / period) * last;
}

}  // namespace edgepose::est
