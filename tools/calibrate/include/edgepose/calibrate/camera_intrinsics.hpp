// SPDX-License-Identifier: Apache-2.0
/// K.yaml: a pinhole camera with distortion as OpenCV FileStorage YAML (the keys OpenCV's
/// samples/cpp/calibration.cpp writes), its reader and the calibration tool's writer.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::calib {

/// What an estimator needs from K.yaml. No OpenCV types, so any estimator can hold one.
struct CameraIntrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< [fx 0 cx; 0 fy cy; 0 0 1] (px)
  std::vector<double> distortion;  ///< k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]: 4, 5, 8, 12 or 14
  int width = 0;                   ///< image_width (px)
  int height = 0;                  ///< image_height (px)
};

/// Reads `path` (camera_matrix 3x3, distortion_coefficients as a 1xN or Nx1 matrix with N in
/// {4, 5, 8, 12, 14}, image_width, image_height; other keys are ignored).
/// Errors: not_found (no such file), corrupt_data (not FileStorage, a key missing, a matrix of the
/// wrong size, a non-finite value, fx/fy or the size not > 0, a bottom row other than 0 0 1);
/// the detail names the file and the key.
core::Result<CameraIntrinsics> read_camera_intrinsics(const char* path);

/// One chessboard view that took part in a calibration.
struct CalibrationView {
  std::string name;            ///< image file, as given on the command line
  double rms_px = 0;           ///< RMS reprojection error of this view's corners
  Eigen::Vector3d rvec_cam_board = Eigen::Vector3d::Zero();  ///< rotation vector, board -> camera
  Eigen::Vector3d t_cam_board_mm = Eigen::Vector3d::Zero();  ///< board origin in the camera (mm)
};

/// The result of a chessboard calibration, as written to K.yaml.
struct CameraCalibration {
  CameraIntrinsics camera;
  double rms_px = 0;                 ///< overall RMS reprojection error (cv::calibrateCamera)
  Eigen::Vector4d std_dev_fx_fy_cx_cy = Eigen::Vector4d::Zero();  ///< 1-sigma of fx fy cx cy (px)
  std::vector<CalibrationView> views;
  int board_cols = 0;                ///< inner corners per row
  int board_rows = 0;                ///< inner corners per column
  double square_mm = 0;
  int flags = 0;                     ///< cv::CALIB_* flags used
  double aspect_ratio = 0;           ///< fx/fy when CALIB_FIX_ASPECT_RATIO was set
};

/// Writes `c` to `path` with the keys and layout of OpenCV's calibration sample: calibration_time,
/// nframes, image_width, image_height, board_width, board_height, square_size (mm), [aspectRatio],
/// flags, camera_matrix, distortion_coefficients (Nx1), avg_reprojection_error,
/// per_view_reprojection_errors, extrinsic_parameters (nframes x 6: rvec, tvec in mm); and, ours,
/// view_names and intrinsics_std_dev (fx fy cx cy).
/// Errors: io_error (cannot create or write the file).
core::Status write_camera_calibration(const char* path, const CameraCalibration& c);

}  // namespace edgepose::calib
