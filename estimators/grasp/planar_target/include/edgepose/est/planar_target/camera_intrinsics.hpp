// SPDX-License-Identifier: Apache-2.0
/// CameraIntrinsics: a pinhole camera with distortion, read from an OpenCV FileStorage YAML
/// (camera_matrix, distortion_coefficients, image_width, image_height: OpenCV's calibration sample).
#pragma once

#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"

namespace edgepose::est::planar_target {

struct CameraIntrinsics {
  cv::Matx33d K = cv::Matx33d::eye();  ///< fx 0 cx; 0 fy cy; 0 0 1 (px)
  cv::Mat distortion = cv::Mat::zeros(1, 5, CV_64F);  ///< k1 k2 p1 p2 [k3 ...], OpenCV's order
  int width = 0;   ///< px
  int height = 0;  ///< px
};

/// Reads `path`. Errors: not_found (no such file), corrupt_data (not FileStorage, a field
/// missing or of the wrong shape, non-positive focal length or size); the detail names the field.
core::Result<CameraIntrinsics> read_camera_intrinsics(const char* path);

}  // namespace edgepose::est::planar_target
