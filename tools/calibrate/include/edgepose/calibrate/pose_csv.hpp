// SPDX-License-Identifier: Apache-2.0
/// The hand-eye pose CSV: one pose per row, x,y,z in mm then a rotation in one of the core's
/// conventions (edgepose/core/rotation.hpp); format in docs/calibration.md.
#pragma once

#include <Eigen/Geometry>
#include <string_view>
#include <vector>

#include "edgepose/core/result.hpp"
#include "edgepose/core/rotation.hpp"

namespace edgepose::calib {

/// How the rotation columns are written. Default: Epson U/V/W (intrinsic Z-Y'-X'') in degrees.
struct PoseCsvFormat {
  core::RotationConvention rotation = core::RotationConvention::intrinsic_zyx;
  bool degrees = true;  ///< Euler angles and rotation vectors in degrees (false: radians)
};

/// Parses CSV text: rows `x_mm,y_mm,z_mm,r1,r2,r3` (7 columns for quaternion_wxyz); blank lines
/// and lines starting with '#' are skipped; the first other line may be a header (its first field
/// is not a number). Each pose is p_parent = T * p_child with the translation in mm.
/// `name` is used in messages. Errors: corrupt_data with "name:LINE: ..." (wrong column count,
/// a field that is not a finite number, a zero quaternion), truncated (no poses at all).
core::Result<std::vector<Eigen::Isometry3d>> parse_pose_csv(std::string_view text, const char* name,
                                                           const PoseCsvFormat& format);

/// Reads and parses the file. Errors: not_found / io_error (cannot read it), and parse_pose_csv's.
core::Result<std::vector<Eigen::Isometry3d>> read_pose_csv(const char* path, const PoseCsvFormat& format);

}  // namespace edgepose::calib
