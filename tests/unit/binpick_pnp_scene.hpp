// SPDX-License-Identifier: Apache-2.0
// Analytic test scenes for the model-based block pose: the block's visible faces projected with
// cv::projectPoints and filled with cv::fillConvexPoly on an 8x supersampled patch (area-averaged
// back, so edges carry their true sub-pixel position), then blur and Gaussian noise. Independent
// of the estimator: it only shares the block frame's definition (block_pose.hpp).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/camera_intrinsics.hpp"

namespace edgepose::test::binpick_pnp {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// The Basler acA3800-10gc (1.67 um pixels, 3840 x 2748) with a 12 mm lens, binned 2x2 to
/// 1920 x 1374: f = 12 mm / 3.34 um = 3592.8 px, principal point at the centre.
inline est::planar_target::CameraIntrinsics basler_camera() {
  est::planar_target::CameraIntrinsics cam;
  const double f = 12e-3 / 3.34e-6;
  cam.K = cv::Matx33d(f, 0, 959.5, 0, f, 686.5, 0, 0, 1);
  cam.width = 1920;
  cam.height = 1374;
  return cam;
}

struct Shading {
  double floor = 45.0;
  double top = 205.0;
  double side_x = 120.0;  ///< the two end faces (normal +-x)
  double side_y = 150.0;  ///< the two long side faces (normal +-y)
  double blur_sigma_px = 0.7;
  double noise_sigma = 2.0;
};

/// Rigid transform from Epson-style numbers: translation (m) and R = Rz(u) Ry(v) Rx(w).
inline Eigen::Matrix4d make_T(double x, double y, double z, double u, double v, double w) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(u, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(w, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  T(0, 3) = x;
  T(1, 3) = y;
  T(2, 3) = z;
  return T;
}

/// A camera `height_m` above the floor looking down (camera z = -floor z), tilted by `tilt` about
/// its x axis: returns T_cam_floor (floor frame: z up, origin below the camera).
inline Eigen::Matrix4d camera_over_floor(double height_m, double tilt_rad) {
  Eigen::Matrix4d T_floor_cam = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d down = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // cam x = floor x, cam z = -floor z
  T_floor_cam.topLeftCorner<3, 3>() = down * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_floor_cam(2, 3) = height_m;
  return T_floor_cam.inverse();
}

/// Paints the block (length x width x height, centred block frame of block_pose.hpp) at T_cam_block
/// into `img` (CV_8UC1, already holding the floor).
inline void paint_block(cv::Mat& img, const est::planar_target::CameraIntrinsics& cam, const Eigen::Matrix4d& T_cam_block,
                        const Shading& shade, double L = 0.144, double W = 0.020, double H = 0.0065) {
  std::vector<cv::Point3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? L / 2 : -L / 2, (i & 2) ? W / 2 : -W / 2, (i & 4) ? H / 2 : -H / 2);
  }
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = T_cam_block(r, c);
  }
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  const cv::Vec3d tvec(T_cam_block(0, 3), T_cam_block(1, 3), T_cam_block(2, 3));
  std::vector<cv::Point2d> px;
  cv::projectPoints(corners, rvec, tvec, cv::Mat(cam.K), cam.distortion, px);
  const cv::Rect box = cv::boundingRect(std::vector<cv::Point2f>(px.begin(), px.end())) + cv::Size(8, 8) - cv::Point(4, 4);
  const cv::Rect roi = box & cv::Rect(0, 0, img.cols, img.rows);
  if (roi.area() == 0) return;
  constexpr int S = 8;
  cv::Mat canvas(roi.height * S, roi.width * S, CV_8UC1);
  cv::resize(img(roi), canvas, canvas.size(), 0, 0, cv::INTER_NEAREST);
  // Camera centre in the block frame decides which faces are seen.
  const Eigen::Vector3d C = -T_cam_block.topLeftCorner<3, 3>().transpose() * T_cam_block.topRightCorner<3, 1>();
  struct Face {
    std::array<int, 4> idx;
    Eigen::Vector3d normal;
    Eigen::Vector3d point;
    double grey;
  };
  const std::array<Face, 6> faces = {{
      {{4, 5, 7, 6}, {0, 0, 1}, {0, 0, H / 2}, shade.top},
      {{0, 2, 3, 1}, {0, 0, -1}, {0, 0, -H / 2}, shade.top},  // the two large faces look alike
      {{1, 3, 7, 5}, {1, 0, 0}, {L / 2, 0, 0}, shade.side_x},
      {{0, 4, 6, 2}, {-1, 0, 0}, {-L / 2, 0, 0}, shade.side_x},
      {{2, 6, 7, 3}, {0, 1, 0}, {0, W / 2, 0}, shade.side_y},
      {{0, 1, 5, 4}, {0, -1, 0}, {0, -W / 2, 0}, shade.side_y},
  }};
  constexpr int kShift = 4;  // fillConvexPoly's fractional bits
  for (const Face& f : faces) {
    if (f.normal.dot(C - f.point) <= 0.0) continue;
    // full-res pixel centre x -> canvas coordinate (x - roi.x + 0.5) * S - 0.5
    std::array<Eigen::Vector2d, 4> q;
    for (std::size_t k = 0; k < 4; ++k) {
      const cv::Point2d p = px[static_cast<std::size_t>(f.idx[k])];
      q[k] = Eigen::Vector2d((p.x - roi.x + 0.5) * S - 0.5, (p.y - roi.y + 0.5) * S - 0.5);
    }
    // fillConvexPoly fills every pixel its outline touches (a 10 x 10 square covers 11 x 11,
    // checked): inset each edge by half a canvas pixel so the filled area is the polygon's.
    Eigen::Vector2d centroid = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    std::array<Eigen::Vector3d, 4> lines;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector2d d = (q[(k + 1) % 4] - q[k]).normalized();
      Eigen::Vector2d n(-d.y(), d.x());
      if (n.dot(centroid - q[k]) < 0) n = -n;  // inward
      const Eigen::Vector2d a = q[k] + 0.5 * n;
      lines[k] = Eigen::Vector3d(n.x(), n.y(), -n.dot(a));
    }
    std::array<cv::Point, 4> poly;
    bool degenerate = false;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d x = lines[(k + 3) % 4].cross(lines[k]);
      if (std::abs(x.z()) < 1e-12) {
        degenerate = true;  // a face seen edge-on
        break;
      }
      poly[k] = cv::Point(static_cast<int>(std::lround(x.x() / x.z() * (1 << kShift))),
                          static_cast<int>(std::lround(x.y() / x.z() * (1 << kShift))));
    }
    if (degenerate) continue;
    cv::fillConvexPoly(canvas, poly.data(), 4, cv::Scalar(f.grey), cv::LINE_8, kShift);
  }
  cv::Mat back;
  cv::resize(canvas, back, roi.size(), 0, 0, cv::INTER_AREA);
  back.copyTo(img(roi));
}

/// True when all eight corners of the block project at least margin_px inside the image.
inline bool in_view(const est::planar_target::CameraIntrinsics& cam, const Eigen::Matrix4d& T_cam_block, double margin_px,
                    double L = 0.144, double W = 0.020, double H = 0.0065) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d X((i & 1) ? L / 2 : -L / 2, (i & 2) ? W / 2 : -W / 2, (i & 4) ? H / 2 : -H / 2);
    const Eigen::Vector3d p = T_cam_block.topLeftCorner<3, 3>() * X + T_cam_block.topRightCorner<3, 1>();
    if (p.z() <= 0) return false;
    const double u = cam.K(0, 0) * p.x() / p.z() + cam.K(0, 2);
    const double v = cam.K(1, 1) * p.y() / p.z() + cam.K(1, 2);
    if (u < margin_px || v < margin_px || u > cam.width - 1 - margin_px || v > cam.height - 1 - margin_px) return false;
  }
  return true;
}

/// Floor, blocks, blur, noise.
inline cv::Mat render(const est::planar_target::CameraIntrinsics& cam, const std::vector<Eigen::Matrix4d>& T_cam_blocks,
                      const Shading& shade, std::uint64_t seed) {
  cv::Mat img(cam.height, cam.width, CV_8UC1, cv::Scalar(shade.floor));
  for (const auto& T : T_cam_blocks) paint_block(img, cam, T, shade);
  cv::Mat f;
  img.convertTo(f, CV_32F);
  if (shade.blur_sigma_px > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), shade.blur_sigma_px);
  cv::Mat noise(f.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, shade.noise_sigma);
  f += noise;
  f.convertTo(img, CV_8U);
  return img;
}

/// Translation error (m) and rotation angle error (rad) of `est` against `truth`, the smaller of
/// the two under the block's 180-degree turn about its z (the reported pose's symmetry).
struct PoseError {
  Eigen::Vector3d dt = Eigen::Vector3d::Zero();  ///< est - truth, parent frame (m)
  double angle_rad = 0.0;
  double du_rad = 0.0;  ///< yaw difference (U), wrapped to (-pi/2, pi/2]
  double tilt_rad = 0.0;  ///< angle between the two z axes
};
inline PoseError pose_error(const Eigen::Matrix4d& est, const Eigen::Matrix4d& truth) {
  PoseError best;
  best.angle_rad = 1e9;
  for (int turn = 0; turn < 2; ++turn) {
    Eigen::Matrix4d T = truth;
    if (turn == 1) T.block<3, 2>(0, 0) *= -1.0;  // truth * Rz(pi)
    const Eigen::Matrix3d dR = T.topLeftCorner<3, 3>().transpose() * est.topLeftCorner<3, 3>();
    const double a = Eigen::AngleAxisd(dR).angle();
    if (a < best.angle_rad) {
      best.angle_rad = a;
      best.dt = est.topRightCorner<3, 1>() - T.topRightCorner<3, 1>();
      double du = std::atan2(est(1, 0), est(0, 0)) - std::atan2(T(1, 0), T(0, 0));
      while (du > kPi / 2) du -= kPi;
      while (du <= -kPi / 2) du += kPi;
      best.du_rad = du;
      best.tilt_rad = std::acos(std::clamp(T.block<3, 1>(0, 2).dot(est.block<3, 1>(0, 2)), -1.0, 1.0));
    }
  }
  return best;
}

}  // namespace edgepose::test::binpick_pnp
