// SPDX-License-Identifier: Apache-2.0
/// Renders one RGB image of the block on the bin floor: ray casting with edge supersampling,
/// directional + ambient lighting with the block's shadow, wood grain, blur and sensor noise.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "edgepose/binpick_sim/cell_model.hpp"

namespace edgepose::binpick_sim {

/// Everything in the scene but the block pose. Defaults are those of docs/binpick-sim.md.
struct SceneConfig {
  CameraModel camera = CameraModel::basler_aca3800_half();
  BlockGeometry block;
  double camera_height_mm = 500.0;  ///< centre of projection above the bin floor
  Eigen::Vector3d light_dir_stage{0.30, -0.20, 1.0};  ///< towards the light, S frame (normalised on use)
  double ambient = 0.35;            ///< ambient term, in units of the albedo
  double diffuse = 0.65;            ///< directional term at normal incidence
  double exposure = 1.0;            ///< linear gain before the 8-bit quantisation
  std::array<double, 3> wood_rgb{0.80, 0.62, 0.42};   ///< block albedo (before grain)
  std::array<double, 3> floor_rgb{0.13, 0.13, 0.14};  ///< bin floor albedo (before texture)
  double grain_contrast = 0.10;     ///< relative albedo swing of the wood grain
  double floor_texture = 0.25;      ///< relative albedo swing of the floor's blotches
  int supersample = 4;              ///< n x n samples on pixels at an edge (1: none)
  double defocus_sigma_px = 0.6;    ///< Gaussian blur sigma (0: none)
  double motion_blur_px = 0.0;      ///< box blur length along motion_angle_deg (0: none)
  double motion_angle_deg = 0.0;    ///< image direction of the motion, from +u towards +v
  double noise_sigma_dn = 2.0;      ///< Gaussian sensor noise per channel, 8-bit digital numbers
  std::uint64_t texture_seed = 1;   ///< the bin floor's and the block's texture (the same block in every image)
};

/// 8-bit RGB image, row-major, 3 bytes per pixel (R, G, B).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Renders images of one scene. The empty bin (lit, textured, blurred) is rendered once at
/// construction; each image re-renders only the block's region and adds fresh noise.
/// render() is const and may run on several threads at once.
class BlockRenderer {
 public:
  explicit BlockRenderer(const SceneConfig& scene);  ///< keeps a copy of `scene`

  /// The block at `pose` (nullptr: no block, the empty bin). Deterministic: the same config,
  /// pose and seed give the same bytes on every platform (own hash-based random numbers).
  RgbImage render(const BlockPose* pose, std::uint64_t seed) const;
  const SceneConfig& scene() const noexcept { return scene_; }

 private:
  void blur(std::vector<float>& plane, int w, int h) const;

  SceneConfig scene_;
  std::array<std::vector<float>, 3> floor_;  ///< linear radiance of the empty bin, blurred
};

/// One-off convenience: BlockRenderer(scene).render(pose, seed).
RgbImage render_block_image(const SceneConfig& scene, const BlockPose* pose, std::uint64_t seed);

/// Pixels of the eight block corners (for tests and the PnP ground truth).
std::array<Eigen::Vector2d, 8> project_block_corners(const SceneConfig& scene, const BlockPose& pose) noexcept;

}  // namespace edgepose::binpick_sim
