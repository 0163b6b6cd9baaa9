// SPDX-License-Identifier: Apache-2.0
// The poses the CAN VM test publishes inside the VM and checks on the host: one generator, so
// both sides agree without a file of expected values.
#pragma once

#include <cstdint>

#include "edgepose/core/pose.hpp"

namespace edgepose::test {

inline constexpr int kCanVmPoseCount = 50;
inline constexpr std::uint8_t kCanVmNodeId = 1;  // docs/edgepose.dbc describes node 1

/// Pose i: a helix in metres, turning about a tilted axis; status cycles through all five.
inline core::PoseMsg can_vm_pose(int i) {
  core::PoseMsg p;
  p.sequence = 250 + static_cast<std::uint64_t>(i);  // wraps past 255 within the run
  p.status = static_cast<core::PoseStatus>(i % 5);
  p.degenerate_axes = static_cast<std::uint8_t>(i % 64);
  p.quality = static_cast<float>(i % 21) / 20.0F;
  p.latency_ns = static_cast<std::int64_t>(i) * 1'700'000;
  p.T_parent_child = Eigen::Isometry3d::Identity();
  p.T_parent_child.translate(Eigen::Vector3d(std::cos(0.2 * i), std::sin(0.2 * i), 0.01 * i - 0.2));
  p.T_parent_child.rotate(Eigen::AngleAxisd(0.13 * i - 3.0, Eigen::Vector3d(0.3, -0.5, 1.0).normalized()));
  return p;
}

}  // namespace edgepose::test
