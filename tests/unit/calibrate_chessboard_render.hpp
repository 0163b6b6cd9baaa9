// SPDX-License-Identifier: Apache-2.0
/// Renders chessboard views through a known pinhole + distortion model (cv::projectPoints), for
/// calibration tests whose answer is known exactly.
#pragma once

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace edgepose::test {

/// The camera the views are rendered with.
struct RenderCamera {
  cv::Matx33d K{620.0, 0.0, 322.5, 0.0, 615.0, 241.0, 0.0, 0.0, 1.0};
  cv::Vec<double, 5> dist{-0.21, 0.09, 0.0012, -0.0007, 0.0};  ///< k1 k2 p1 p2 k3
  cv::Size size{640, 480};
};

/// A board of `cols` x `rows` inner corners and `square_mm` squares, corner (0,0) at the board
/// origin, x along rows, as edgepose::calib::ChessboardSpec describes it. The board pose is
/// rvec/tvec (board -> camera, mm). Squares are filled as polygons whose edges are sampled 8 times
/// per side, so distortion curves them; drawn at 4x and area-averaged down (anti-aliased), then
/// Gaussian noise of `noise_sigma` grey levels is added.
inline cv::Mat render_chessboard(const RenderCamera& cam, int cols, int rows, double square_mm, const cv::Vec3d& rvec,
                                 const cv::Vec3d& tvec, double noise_sigma, cv::RNG& rng) {
  constexpr int kSuper = 4;
  constexpr int kShift = 8;  // fillPoly fixed-point bits
  constexpr int kEdgeSamples = 8;
  // Hi-res pixel centres: x_hi = 4 x + 1.5 for INTER_AREA's 4x4 blocks.
  cv::Matx33d K_hi = cam.K;
  K_hi(0, 0) *= kSuper;
  K_hi(1, 1) *= kSuper;
  K_hi(0, 2) = kSuper * cam.K(0, 2) + 1.5;
  K_hi(1, 2) = kSuper * cam.K(1, 2) + 1.5;
  cv::Mat hi(cam.size.height * kSuper, cam.size.width * kSuper, CV_8UC1, cv::Scalar(110));

  auto project_polygon = [&](double x0, double y0, double x1, double y1) {
    std::vector<cv::Point3d> pts;
    const double xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
    for (int side = 0; side < 4; ++side) {
      const int n = (side + 1) % 4;
      for (int k = 0; k < kEdgeSamples; ++k) {
        const double t = static_cast<double>(k) / kEdgeSamples;
        pts.emplace_back(xs[side] + t * (xs[n] - xs[side]), ys[side] + t * (ys[n] - ys[side]), 0.0);
      }
    }
    std::vector<cv::Point2d> img;
    cv::projectPoints(pts, rvec, tvec, K_hi, cam.dist, img);
    std::vector<cv::Point> poly;
    for (const auto& p : img) {
      poly.emplace_back(static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift))));
    }
    return poly;
  };
  // The white sheet: one square of margin around the (cols+1) x (rows+1) squares.
  const double s = square_mm;
  std::vector<std::vector<cv::Point>> sheet{project_polygon(-2 * s, -2 * s, cols * s + s, rows * s + s)};
  cv::fillPoly(hi, sheet, cv::Scalar(235), cv::LINE_8, kShift);
  std::vector<std::vector<cv::Point>> black;
  for (int r = -1; r < rows; ++r) {
    for (int c = -1; c < cols; ++c) {
      if (((r + c) & 1) == 0) black.push_back(project_polygon(c * s, r * s, (c + 1) * s, (r + 1) * s));
    }
  }
  cv::fillPoly(hi, black, cv::Scalar(25), cv::LINE_8, kShift);
  cv::Mat lo;
  cv::resize(hi, lo, cam.size, 0, 0, cv::INTER_AREA);
  if (noise_sigma > 0) {
    cv::Mat noise(lo.size(), CV_16SC1);
    rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
    cv::Mat sum;
    lo.convertTo(sum, CV_16SC1);
    sum += noise;
    sum.convertTo(lo, CV_8UC1);  // saturates
  }
  return lo;
}

/// Twelve board poses seen from 380..560 mm with tilts up to ~35 deg about several axes, the
/// board kept inside the 640x480 view (a 9x6 board of 25 mm squares).
inline std::vector<std::pair<cv::Vec3d, cv::Vec3d>> chessboard_poses() {
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> p;
  const double tilt[12][3] = {{0.0, 0.0, 0.0},    {0.45, 0.0, 0.05}, {-0.45, 0.1, 0.0}, {0.0, 0.5, -0.1},
                              {0.1, -0.5, 0.1},   {0.35, 0.35, 0.3}, {-0.3, 0.4, -0.2}, {0.3, -0.35, 0.5},
                              {-0.35, -0.3, -0.4}, {0.2, 0.15, 1.2}, {-0.15, 0.25, -0.9}, {0.55, 0.1, 0.2}};
  for (int i = 0; i < 12; ++i) {
    const double z = 380.0 + 16.0 * i;
    // Board centre (100, 62.5) mm placed near the optical axis, shifted a little per view.
    const cv::Vec3d r(tilt[i][0], tilt[i][1], tilt[i][2]);
    cv::Matx33d R;
    cv::Rodrigues(r, R);
    const cv::Vec3d centre(100.0, 62.5, 0.0);
    const cv::Vec3d shift(((i % 3) - 1) * 30.0, ((i % 2) ? 20.0 : -20.0), z);
    p.emplace_back(r, shift - R * centre);
  }
  return p;
}

}  // namespace edgepose::test
