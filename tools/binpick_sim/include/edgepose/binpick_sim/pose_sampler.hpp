// SPDX-License-Identifier: Apache-2.0
/// Draws block poses for a training or test set: anywhere on the floor in view, any yaw, small
/// tilts, resting on a stack of 0..max_stack blocks.
#pragma once

#include <cstdint>
#include <vector>

#include "edgepose/binpick_sim/block_renderer.hpp"

namespace edgepose::binpick_sim {

struct PoseRanges {
  double x_half_mm = 60.0;     ///< X uniform in [-x_half, x_half]
  double y_half_mm = 40.0;     ///< Y uniform in [-y_half, y_half]
  double tilt_max_deg = 4.0;   ///< V and W uniform in [-tilt_max, tilt_max]
  int max_stack = 2;           ///< blocks underneath: uniform in 0..max_stack (6.5 mm each)
  double support_jitter_mm = 1.5;  ///< extra height, uniform in [0, jitter] (uneven support)
  double margin_px = 24.0;     ///< every projected corner this far inside the image
};

/// `count` poses, canonical (U in [-90, 90)). The block rests with its lowest corner on the
/// support level; a draw whose block leaves the image (margin) is redrawn. Pose i depends only
/// on (seed, i). Throws std::runtime_error if the ranges leave no room in the image.
std::vector<BlockPose> sample_poses(const SceneConfig& scene, const PoseRanges& ranges, std::size_t count,
                                    std::uint64_t seed);

}  // namespace edgepose::binpick_sim
