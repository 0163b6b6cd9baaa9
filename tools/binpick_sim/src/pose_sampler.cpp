// SPDX-License-Identifier: Apache-2.0
// Random block poses in view, resting on a stack (docs/binpick-sim.md, "Poses").
#include "edgepose/binpick_sim/pose_sampler.hpp"

#include <algorithm>
#include <stdexcept>

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::binpick_sim {

namespace {
constexpr std::uint64_t kPoseStream = 0xB10C;
constexpr int kMaxDraws = 1000;
}  // namespace

std::vector<BlockPose> sample_poses(const SceneConfig& scene, const PoseRanges& r, std::size_t count,
                                    std::uint64_t seed) {
  std::vector<BlockPose> poses;
  poses.reserve(count);
  const auto corners = scene.block.corners_mm();
  for (std::size_t i = 0; i < count; ++i) {
    tunnel_sim::HashRandom rng(seed, kPoseStream, i);
    bool placed = false;
    for (int draw = 0; draw < kMaxDraws && !placed; ++draw) {
      BlockPose p;
      p.x_mm = (2.0 * rng.uniform() - 1.0) * r.x_half_mm;
      p.y_mm = (2.0 * rng.uniform() - 1.0) * r.y_half_mm;
      p.u_deg = -90.0 + 180.0 * rng.uniform();
      p.v_deg = (2.0 * rng.uniform() - 1.0) * r.tilt_max_deg;
      p.w_deg = (2.0 * rng.uniform() - 1.0) * r.tilt_max_deg;
      const int stack = std::min(r.max_stack, static_cast<int>(rng.uniform() * (r.max_stack + 1)));
      // Rest the lowest corner on the support: the top of `stack` blocks plus the jitter.
      p.z_mm = 0.0;
      const Eigen::Isometry3d T = stage_from_block(p);
      double lowest = 1e300;
      for (const Eigen::Vector3d& c : corners) lowest = std::min(lowest, (T * c).z());
      p.z_mm = stack * scene.block.thickness_mm + r.support_jitter_mm * rng.uniform() - lowest;
      bool inside = true;
      for (const Eigen::Vector2d& px : project_block_corners(scene, p)) {
        inside = inside && px.x() >= r.margin_px && px.y() >= r.margin_px &&
                 px.x() <= scene.camera.width - 1 - r.margin_px && px.y() <= scene.camera.height - 1 - r.margin_px;
      }
      if (inside) {
        poses.push_back(p);
        placed = true;
      }
    }
    if (!placed) throw std::runtime_error("sample_poses: no pose in view after 1000 draws; shrink the ranges");
  }
  return poses;
}

}  // namespace edgepose::binpick_sim
