// SPDX-License-Identifier: Apache-2.0
/// Hand-eye calibration (AX = XB) and robot-world hand-eye calibration (AX = ZB) on OpenCV's
/// cv::calibrateHandEye / cv::calibrateRobotWorldHandEye, with a degeneracy check and residuals.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string_view>

#include "edgepose/core/result.hpp"

namespace edgepose::calib {

/// Where the camera is. Eye-in-hand: on the flange, target fixed; X = T_gripper_cam.
/// Eye-to-hand: fixed in the cell, target on the flange; X = T_base_cam.
enum class HandEyeMode { eye_in_hand, eye_to_hand };

/// AX = XB solvers (tsai .. daniilidis, cv::calibrateHandEye) and AX = ZB solvers (shah, li,
/// cv::calibrateRobotWorldHandEye).
enum class HandEyeMethod { tsai, park, horaud, andreff, daniilidis, shah, li };

std::string_view to_string(HandEyeMode m) noexcept;
std::string_view to_string(HandEyeMethod m) noexcept;
std::optional<HandEyeMode> parse_hand_eye_mode(std::string_view s) noexcept;  ///< "eye-in-hand" | "eye-to-hand"
std::optional<HandEyeMethod> parse_hand_eye_method(std::string_view s) noexcept;
constexpr bool is_robot_world(HandEyeMethod m) noexcept { return m == HandEyeMethod::shah || m == HandEyeMethod::li; }

struct HandEyeConfig {
  HandEyeMode mode = HandEyeMode::eye_in_hand;
  HandEyeMethod method = HandEyeMethod::tsai;
  int min_poses = 3;               ///< fewer poses are refused (two motions are the minimum, Tsai 1989)
  double min_rotation_deg = 5.0;   ///< a relative robot motion rotating less carries no axis information
  double min_axis_angle_deg = 10;  ///< the rotation axes of the informative motions must spread this much
};

/// AX = XB consistency over every pair of poses (i < j): A_ij the robot motion, B_ij the target
/// motion seen by the camera, E = (X B)^-1 (A X); its rotation angle and translation length.
struct HandEyeResiduals {
  int pairs = 0;
  double rms_translation_mm = 0;
  double max_translation_mm = 0;
  double rms_rotation_deg = 0;
  double max_rotation_deg = 0;
  int worst_i = -1;  ///< rows (0-based) of the pair with the largest rotation residual
  int worst_j = -1;
  /// Median of |angle(A_ij) - angle(B_ij)| (deg): rigid motions keep their angle, so a large value
  /// means the two files do not describe the same motions (row order, rotation convention, units).
  double median_angle_mismatch_deg = 0;
};

struct HandEyeResult {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  ///< T_gripper_cam or T_base_cam (mm)
  /// Robot-world methods: the other unknown, T_base_target (eye-in-hand) or T_gripper_target
  /// (eye-to-hand), in mm; identity otherwise.
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
  HandEyeResiduals residuals;
  double max_motion_rotation_deg = 0;  ///< the largest relative robot rotation among the pairs
  double max_axis_spread_deg = 0;      ///< the largest angle between two informative rotation axes
};

/// Solves for X from paired poses: T_base_gripper (robot controller, mm) and T_cam_target (e.g.
/// solvePnP on a calibration target, mm), row i of each taken at the same time.
/// Errors: invalid_argument (different counts, or bad config), corrupt_data (degenerate input:
/// fewer than min_poses poses, every relative rotation below min_rotation_deg, or all rotation
/// axes within min_axis_angle_deg of one axis; OpenCV failing or returning non-finite values).
core::Result<HandEyeResult> calibrate_hand_eye(std::span<const Eigen::Isometry3d> T_base_gripper,
                                               std::span<const Eigen::Isometry3d> T_cam_target,
                                               const HandEyeConfig& config);

/// The AX = XB residuals of a given X (for a result, or for checking a stored HE.yaml on new poses).
HandEyeResiduals hand_eye_residuals(std::span<const Eigen::Isometry3d> T_base_gripper,
                                    std::span<const Eigen::Isometry3d> T_cam_target, HandEyeMode mode,
                                    const Eigen::Isometry3d& X);

/// Rotation angle of R in degrees, in [0, 180].
double rotation_angle_deg(const Eigen::Matrix3d& R) noexcept;

}  // namespace edgepose::calib
