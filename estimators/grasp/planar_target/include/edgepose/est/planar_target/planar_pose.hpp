// SPDX-License-Identifier: Apache-2.0
/// PlanarPose: camera-from-target pose from planar 3D-2D correspondences: IPPE's two solutions
/// (Collins & Bartoli, IJCV 2014), the one with the smaller reprojection error, then LM.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"
#include "edgepose/est/planar_target/camera_intrinsics.hpp"

namespace edgepose::est::planar_target {

struct PlanarPoseResult {
  Eigen::Matrix4d T_cam_target = Eigen::Matrix4d::Identity();  ///< m
  /// Covariance of [tx ty tz rx ry rz] (m, rad; rotation as a right perturbation, PoseMsg's
  /// convention): sigma^2 (J^T J)^-1 with J the reprojection Jacobian at the optimum and
  /// sigma^2 = |r|^2 / (2n - 6), the residual variance.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double reproj_px = 0.0;        ///< RMS reprojection error after LM
  double other_reproj_px = 0.0;  ///< RMS error of IPPE's other solution after LM (inf: none)
  /// IPPE's other solution after LM (valid when other_reproj_px is finite), so a caller with a
  /// prior (a block lying on a known floor) can choose between two close explanations.
  Eigen::Matrix4d T_cam_target_other = Eigen::Matrix4d::Identity();  ///< m
};

/// Object points lie on z = 0 (m), image points are pixels of the distorted image.
/// Errors: invalid_argument (fewer than 4 points, sizes differ), corrupt_data (the solver failed).
/// allocation boundary: solvePnPGeneric, solvePnPRefineLM and projectPoints allocate inside OpenCV.
/// The covariance itself is fixed-size Eigen.
core::Result<PlanarPoseResult> solve_planar_pose(const std::vector<cv::Point3f>& object_m,
                                                 const std::vector<cv::Point2f>& image_px,
                                                 const CameraIntrinsics& camera) noexcept;

}  // namespace edgepose::est::planar_target
