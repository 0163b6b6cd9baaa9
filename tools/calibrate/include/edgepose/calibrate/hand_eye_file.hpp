// SPDX-License-Identifier: Apache-2.0
/// HE.yaml: a hand-eye result as OpenCV FileStorage YAML (a 4x4 `T` in metres, the mode and the
/// residuals), its writer and a reader for the estimators that map camera poses to the robot base.
#pragma once

#include <Eigen/Geometry>

#include "edgepose/calibrate/hand_eye.hpp"
#include "edgepose/calibrate/pose_csv.hpp"

namespace edgepose::calib {

/// What a consumer of HE.yaml needs.
struct HandEyeTransform {
  HandEyeMode mode = HandEyeMode::eye_to_hand;
  /// eye-to-hand: T_base_cam (a camera pose p_base = T * p_cam maps straight to the base);
  /// eye-in-hand: T_gripper_cam (p_base = T_base_gripper(now) * T * p_cam). Translation in metres.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

/// Writes `result` to `path`: mode, method, T_name, T (4x4, m), [Z_name, Z (4x4, m): robot-world
/// methods], poses, rotation_convention and angle unit of the CSVs, and the residuals
/// (residual_pairs, rms/max_translation_mm, rms/max_rotation_deg, median_angle_mismatch_deg).
/// Errors: io_error (cannot create the file).
core::Status write_hand_eye(const char* path, const HandEyeResult& result, const HandEyeConfig& config,
                            int poses, const PoseCsvFormat& csv_format);

/// Reads `mode` and `T` from `path`. Errors: not_found (no file), corrupt_data (not FileStorage,
/// mode missing or unknown, T missing, not 4x4, non-finite, bottom row not 0 0 0 1, or its
/// rotation not orthonormal with det +1 to 1e-6); the detail names the file and key.
core::Result<HandEyeTransform> read_hand_eye(const char* path);

}  // namespace edgepose::calib
