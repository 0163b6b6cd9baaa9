// SPDX-License-Identifier: Apache-2.0
// K.yaml reader and writer on cv::FileStorage; OpenCV exceptions become Errors here.
#include "edgepose/calibrate/camera_intrinsics.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>

#include "calibration_file.hpp"

namespace edgepose::calib {

namespace {

constexpr const char* kWhere = "camera_yaml";

core::Error corrupt(const char* path, const char* what) {
  return core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, what);
}

bool all_finite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -1e300, 1e300); }

bool valid_distortion_count(int n) { return n == 4 || n == 5 || n == 8 || n == 12 || n == 14; }

}  // namespace

core::Result<CameraIntrinsics> read_camera_intrinsics(const char* path) {
  struct stat st {};
  if (::stat(path, &st) != 0) {
    return core::fail(core::make_sys_error(core::Errc::not_found, errno, kWhere, "%s: cannot open intrinsics file", path));
  }
  CameraIntrinsics cam;
  char what[160];
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return core::fail(corrupt(path, "not an OpenCV FileStorage file (YAML/XML/JSON)"));

    const cv::FileNode k_node = fs["camera_matrix"];
    if (k_node.empty()) return core::fail(corrupt(path, "camera_matrix missing"));
    cv::Mat K;
    k_node >> K;
    if (K.rows != 3 || K.cols != 3 || K.channels() != 1) {
      std::snprintf(what, sizeof what, "camera_matrix is %dx%d, expected 3x3", K.rows, K.cols);
      return core::fail(corrupt(path, what));
    }
    K.convertTo(K, CV_64F);
    if (!all_finite(K)) return core::fail(corrupt(path, "camera_matrix has a non-finite value"));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) cam.K(r, c) = K.at<double>(r, c);
    }

    const cv::FileNode d_node = fs["distortion_coefficients"];
    if (d_node.empty()) return core::fail(corrupt(path, "distortion_coefficients missing (write zeros for none)"));
    cv::Mat d;
    d_node >> d;
    const int n = static_cast<int>(d.total());
    if ((d.rows != 1 && d.cols != 1) || d.channels() != 1 || !valid_distortion_count(n)) {
      std::snprintf(what, sizeof what, "distortion_coefficients is %dx%d, expected a vector of 4, 5, 8, 12 or 14",
                    d.rows, d.cols);
      return core::fail(corrupt(path, what));
    }
    d.convertTo(d, CV_64F);
    if (!all_finite(d)) return core::fail(corrupt(path, "distortion_coefficients has a non-finite value"));
    cam.distortion.assign(d.ptr<double>(), d.ptr<double>() + n);

    for (const char* key : {"image_width", "image_height"}) {
      const cv::FileNode node = fs[key];
      if (node.empty() || !node.isInt()) {
        std::snprintf(what, sizeof what, "%s missing or not an integer", key);
        return core::fail(corrupt(path, what));
      }
      (key[6] == 'w' ? cam.width : cam.height) = static_cast<int>(node);
    }
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  if (cam.K(0, 0) <= 0.0 || cam.K(1, 1) <= 0.0) return core::fail(corrupt(path, "camera_matrix focal lengths must be > 0"));
  if (cam.K(1, 0) != 0.0 || cam.K(2, 0) != 0.0 || cam.K(2, 1) != 0.0 || cam.K(2, 2) != 1.0) {
    return core::fail(corrupt(path, "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1]"));
  }
  if (cam.width <= 0 || cam.height <= 0) return core::fail(corrupt(path, "image_width and image_height must be > 0"));
  return cam;
}

core::Status write_camera_calibration(const char* path, const CameraCalibration& c) {
  try {
    cv::FileStorage fs;
    if (auto opened = open_calibration_file(path, kWhere, fs); !opened) return opened;
    fs << "nframes" << static_cast<int>(c.views.size());
    fs << "image_width" << c.camera.width;
    fs << "image_height" << c.camera.height;
    fs << "board_width" << c.board_cols;
    fs << "board_height" << c.board_rows;
    fs << "square_size" << c.square_mm;
    if (c.aspect_ratio > 0.0) fs << "aspectRatio" << c.aspect_ratio;
    fs << "flags" << c.flags;
    cv::Mat K(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) K.at<double>(r, col) = c.camera.K(r, col);
    }
    fs << "camera_matrix" << K;
    fs << "distortion_coefficients" << cv::Mat(c.camera.distortion, true);  // Nx1, as the sample writes it
    fs << "avg_reprojection_error" << c.rms_px;
    cv::Mat per_view(static_cast<int>(c.views.size()), 1, CV_32F);
    cv::Mat extrinsics(static_cast<int>(c.views.size()), 6, CV_64F);
    for (int i = 0; i < per_view.rows; ++i) {
      const CalibrationView& v = c.views[static_cast<std::size_t>(i)];
      per_view.at<float>(i) = static_cast<float>(v.rms_px);
      for (int j = 0; j < 3; ++j) {
        extrinsics.at<double>(i, j) = v.rvec_cam_board(j);
        extrinsics.at<double>(i, 3 + j) = v.t_cam_board_mm(j);
      }
    }
    fs << "per_view_reprojection_errors" << per_view;
    fs << "extrinsic_parameters" << extrinsics;
    fs << "view_names" << "[";
    for (const CalibrationView& v : c.views) fs << v.name;
    fs << "]";
    fs << "intrinsics_std_dev" << cv::Mat(cv::Vec4d(c.std_dev_fx_fy_cx_cy(0), c.std_dev_fx_fy_cx_cy(1),
                                                   c.std_dev_fx_fy_cx_cy(2), c.std_dev_fx_fy_cx_cy(3)));
    fs.release();
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::io_error, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  return {};
}

}  // namespace edgepose::calib
