// SPDX-License-Identifier: Apache-2.0
/// The simulated bin-picking cell: the Basler camera's pinhole model, the wooden block, the
/// stage frame and the block poses, and the transforms between them (docs/binpick-sim.md).
#pragma once

#include <Eigen/Geometry>
#include <array>

namespace edgepose::binpick_sim {

/// Pinhole camera with radial distortion (OpenCV's model, k1 k2 only; p1 = p2 = k3 = 0).
struct CameraModel {
  int width = 0;   ///< px
  int height = 0;  ///< px
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< px
  double k1 = 0, k2 = 0;                  ///< radial distortion coefficients

  /// Basler acA3800-10gc (3840 x 2748, 1.67 um pixels) with a 12 mm lens, binned to half
  /// resolution 1920 x 1374: 3.34 um pixels, f = 12 / 0.00334 = 3592.8 px, principal point at
  /// the sensor centre in OpenCV's pixel-centre convention ((1920 - 1) / 2, (1374 - 1) / 2).
  static CameraModel basler_aca3800_half(double k1 = 0.0, double k2 = 0.0) noexcept;

  /// Pixel of a point in the camera frame (z > 0), distortion applied.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const noexcept;
  /// Normalised undistorted image coordinates (x/z, y/z) of a pixel: inverts the distortion by
  /// fixed-point iteration (as cv::undistortPoints does; converges for mild distortion).
  Eigen::Vector2d normalised(double u, double v) const noexcept;
};

/// The block: a box, centred on its own frame B (x along the length, y along the width, z along
/// the thickness).
struct BlockGeometry {
  double length_mm = 144.0;
  double width_mm = 20.0;
  double thickness_mm = 6.5;
  Eigen::Vector3d half_extents_mm() const noexcept { return {length_mm / 2, width_mm / 2, thickness_mm / 2}; }
  /// The eight corners in B (mm), index bit 0 -> +x, bit 1 -> +y, bit 2 -> +z.
  std::array<Eigen::Vector3d, 8> corners_mm() const noexcept;
};

/// A block pose in the stage frame S (origin on the bin floor below the camera's centre of
/// projection, z up towards the camera, x along the image's +u, y along the image's -v).
/// X Y Z: the block centre in S (mm). U V W: Epson intrinsic Z-Y'-X'' angles of R_stage_block
/// (deg), R = Rz(U) Ry(V) Rx(W).
struct BlockPose {
  double x_mm = 0, y_mm = 0, z_mm = 0;
  double u_deg = 0, v_deg = 0, w_deg = 0;
};

/// The same physical pose written with U in [-90, 90): the block is symmetric under a half turn
/// about its z axis, and Rz(U) Ry(V) Rx(W) Rz(180) = Rz(U + 180) Ry(-V) Rx(-W).
BlockPose canonical_pose(const BlockPose& p) noexcept;

/// T_stage_block in mm.
Eigen::Isometry3d stage_from_block(const BlockPose& p) noexcept;
/// The pose of T_stage_block (mm), U V W from the core's intrinsic_zyx, then canonical.
BlockPose pose_from_stage_block(const Eigen::Isometry3d& T_stage_block) noexcept;

/// The camera looks straight down at the floor from `camera_height_mm`:
/// T_cam_stage = [diag(1, -1, -1) | (0, 0, h)] (mm).
Eigen::Isometry3d camera_from_stage(double camera_height_mm) noexcept;

}  // namespace edgepose::binpick_sim
