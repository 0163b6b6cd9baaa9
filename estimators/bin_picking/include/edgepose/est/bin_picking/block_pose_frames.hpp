// SPDX-License-Identifier: Apache-2.0
/// Block poses in the robot's frames: the symmetry canonicalisation, the hand-eye file (HE.yaml,
/// a 4x4 `T` = T_base_cam), base-from-block, Epson X/Y/Z/U/V/W numbers and the PoseMsg.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/est/bin_picking/block_pose.hpp"

namespace edgepose::est::binpick {

/// The block's symmetry group as reported: a 144 x 20 x 6.5 mm box looks the same turned 180 deg
/// about its z (the top face's normal), and its two large faces are alike, so the face it lies
/// on is not observable either. The estimator always reports z out of the visible face (the flip
/// is fixed by construction); this picks, of the pose and the pose turned 180 deg about z, the
/// one whose U (Epson intrinsic Z-Y'-X'' in the parent frame, = the angle of the block's x axis
/// in the parent's XY plane) lies in (-90, 90] deg. Turning about z keeps the origin (it lies
/// on z). `covariance` (PoseMsg convention), when given, is carried along.
Eigen::Matrix4d canonical_block_pose(const Eigen::Matrix4d& T_parent_block,
                                     Eigen::Matrix<double, 6, 6>* covariance = nullptr) noexcept;

/// Reads HE.yaml: OpenCV FileStorage with a 4x4 matrix `T` = T_base_cam (m), as the hand-eye
/// calibration writes it. Errors: not_found (no file), corrupt_data (not FileStorage, no `T`, not
/// 4x4, last row not 0 0 0 1, rotation part not orthonormal with det +1 within 1e-6).
core::Result<Eigen::Matrix4d> read_hand_eye(const char* path);

/// Base-from-block: T_base_block = T_base_cam * T_cam_block (ROBOT_CELL.md), the covariance
/// carried into the base frame, canonical again in the base frame (U is the robot's).
/// No allocation, no throw.
BlockPose to_base_frame(const BlockPose& in_cam, const Eigen::Matrix4d& T_base_cam) noexcept;

/// X, Y, Z in mm and U, V, W in degrees (Epson: R = Rz(U) Ry(V) Rx(W), core::RotationConvention
/// intrinsic_zyx) of a parent-from-block transform.
std::array<double, 6> to_xyzuvw_mm_deg(const Eigen::Matrix4d& T_parent_block) noexcept;

/// The PoseMsg a sink publishes: parent/child names, the pose and covariance, status (ok, or
/// no_target with an identity pose when not found: never a made-up pose marked usable), quality.
core::PoseMsg to_pose_msg(const BlockPose& pose, const core::FrameName& parent, std::uint64_t sequence,
                          std::int64_t t_capture_ns) noexcept;

}  // namespace edgepose::est::binpick
