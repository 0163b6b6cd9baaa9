// SPDX-License-Identifier: Apache-2.0
/// Camera intrinsics from chessboard views: corner detection (cv::findChessboardCorners +
/// cv::cornerSubPix) and Zhang's calibration (cv::calibrateCamera), as OpenCV's calibration sample.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "edgepose/calibrate/camera_intrinsics.hpp"

namespace edgepose::calib {

/// A chessboard by its inner corners (9x6 for OpenCV's left01..left14.jpg) and its square size.
struct ChessboardSpec {
  int cols = 9;          ///< inner corners per row
  int rows = 6;          ///< inner corners per column
  double square_mm = 0;  ///< side of one square (mm), > 0
};

/// The corners found in one image (empty when the board was not found).
struct ChessboardView {
  std::string name;                  ///< image file, for messages and K.yaml
  std::vector<cv::Point2f> corners;  ///< cols*rows corners, row by row, sub-pixel refined
  bool found = false;
};

/// Finds the board's inner corners in an 8-bit grey image and refines them to sub-pixel
/// (11x11 window, 30 iterations or 0.01 px, the sample's settings). Returns false when the board
/// is not found completely. Never throws (OpenCV errors count as not found).
bool find_chessboard(const cv::Mat& grey, const ChessboardSpec& board, std::vector<cv::Point2f>& corners);

struct CameraCalibrationConfig {
  ChessboardSpec board;
  int min_views = 5;              ///< refuse fewer usable views (Zhang needs 3; 5+ for a stable k3)
  bool fix_aspect_ratio = false;  ///< CALIB_FIX_ASPECT_RATIO with fx/fy = aspect_ratio
  double aspect_ratio = 1.0;
  bool zero_tangent = false;      ///< CALIB_ZERO_TANGENT_DIST
  bool fix_principal_point = false;  ///< CALIB_FIX_PRINCIPAL_POINT (at the image centre)
};

/// Calibrates from the views where the board was found (those not found are skipped).
/// Errors: invalid_argument (bad board spec, image size not > 0), corrupt_data (fewer than
/// min_views usable views: the detail counts them and names the images without a board;
/// OpenCV failing to converge).
core::Result<CameraCalibration> calibrate_camera(const std::vector<ChessboardView>& views, cv::Size image_size,
                                                 const CameraCalibrationConfig& config);

}  // namespace edgepose::calib
