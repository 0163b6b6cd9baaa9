// SPDX-License-Identifier: Apache-2.0
// Chessboard corners and cv::calibrateCamera (Zhang 2000, "A flexible new technique for camera
// calibration"); the corner refinement settings follow OpenCV's samples/cpp/calibration.cpp.
#include "edgepose/calibrate/chessboard_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace edgepose::calib {

namespace {

constexpr const char* kWhere = "calibrate_camera";

// The board's corners in its own frame: x along a row, y down the columns, z = 0 (mm).
std::vector<cv::Point3f> board_points(const ChessboardSpec& b) {
  std::vector<cv::Point3f> p;
  p.reserve(static_cast<std::size_t>(b.cols * b.rows));
  for (int r = 0; r < b.rows; ++r) {
    for (int c = 0; c < b.cols; ++c) {
      p.emplace_back(static_cast<float>(c * b.square_mm), static_cast<float>(r * b.square_mm), 0.0f);
    }
  }
  return p;
}

}  // namespace

bool find_chessboard(const cv::Mat& grey, const ChessboardSpec& board, std::vector<cv::Point2f>& corners) {
  corners.clear();
  if (grey.empty() || grey.type() != CV_8UC1 || board.cols < 2 || board.rows < 2) return false;
  try {
    const cv::Size pattern(board.cols, board.rows);
    const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
    if (!cv::findChessboardCorners(grey, pattern, corners, flags)) {
      corners.clear();
      return false;
    }
    cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  } catch (const cv::Exception&) {
    corners.clear();
    return false;
  }
  return corners.size() == static_cast<std::size_t>(board.cols * board.rows);
}

core::Result<CameraCalibration> calibrate_camera(const std::vector<ChessboardView>& views, cv::Size image_size,
                                                 const CameraCalibrationConfig& config) {
  const ChessboardSpec& b = config.board;
  if (b.cols < 2 || b.rows < 2 || !(b.square_mm > 0.0) || !std::isfinite(b.square_mm)) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "board %dx%d with %g mm squares: need at least 2x2 inner corners and a size > 0",
                                       b.cols, b.rows, b.square_mm));
  }
  if (image_size.width <= 0 || image_size.height <= 0) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "image size must be > 0"));
  }
  const std::size_t n_corners = static_cast<std::size_t>(b.cols * b.rows);
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<const ChessboardView*> used;
  std::string missing;
  for (const ChessboardView& v : views) {
    if (v.found && v.corners.size() == n_corners) {
      image_points.push_back(v.corners);
      used.push_back(&v);
    } else {
      missing += missing.empty() ? v.name : ", " + v.name;
    }
  }
  const int min_views = std::max(config.min_views, 3);
  if (static_cast<int>(used.size()) < min_views) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "only %zu of %zu images show the %dx%d board (need >= %d); no board in: %s",
                                       used.size(), views.size(), b.cols, b.rows, min_views,
                                       missing.empty() ? "-" : missing.c_str()));
  }
  const std::vector<std::vector<cv::Point3f>> object_points(used.size(), board_points(b));

  int flags = 0;
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  if (config.fix_aspect_ratio) {
    flags |= cv::CALIB_FIX_ASPECT_RATIO;
    K.at<double>(0, 0) = config.aspect_ratio;  // OpenCV keeps fx/fy of the initial K
  }
  if (config.zero_tangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (config.fix_principal_point) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;

  CameraCalibration out;
  cv::Mat dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intr, std_extr, per_view;
  try {
    // allocation boundary: cv::calibrateCamera (a tool, not a real-time path)
    out.rms_px = cv::calibrateCamera(object_points, image_points, image_size, K, dist, rvecs, tvecs, std_intr, std_extr,
                                     per_view, flags);
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "cv::calibrateCamera failed: %s", e.msg.c_str()));
  }
  if (!std::isfinite(out.rms_px) || !cv::checkRange(K) || !cv::checkRange(dist)) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "calibration did not converge (non-finite result)"));
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.camera.K(r, c) = K.at<double>(r, c);
  }
  out.camera.distortion.assign(dist.ptr<double>(), dist.ptr<double>() + dist.total());
  out.camera.width = image_size.width;
  out.camera.height = image_size.height;
  for (int i = 0; i < 4 && i < static_cast<int>(std_intr.total()); ++i) out.std_dev_fx_fy_cx_cy(i) = std_intr.at<double>(i);
  // With the aspect ratio held, fx = aspect * fy is not a free parameter (OpenCV reports 0).
  if (config.fix_aspect_ratio) out.std_dev_fx_fy_cx_cy(0) = config.aspect_ratio * out.std_dev_fx_fy_cx_cy(1);
  for (std::size_t i = 0; i < used.size(); ++i) {
    CalibrationView v;
    v.name = used[i]->name;
    v.rms_px = per_view.at<double>(static_cast<int>(i));
    for (int j = 0; j < 3; ++j) {
      v.rvec_cam_board(j) = rvecs[i].at<double>(j);
      v.t_cam_board_mm(j) = tvecs[i].at<double>(j);
    }
    out.views.push_back(v);
  }
  out.board_cols = b.cols;
  out.board_rows = b.rows;
  out.square_mm = b.square_mm;
  out.flags = flags;
  out.aspect_ratio = config.fix_aspect_ratio ? config.aspect_ratio : 0.0;
  return out;
}

}  // namespace edgepose::calib
