// SPDX-License-Identifier: Apache-2.0
// Shared by the runner's camera tests: a pinhole camera, views of a real textured image (graf1,
// OpenCV's sample data) rendered at known poses, board files, and the pose-file CSV read back.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_files.hpp"

namespace edgepose::test::camera {

// 640 x 480, fx = fy = 600, centre (320, 240), no distortion: written as K.yaml below.
inline const cv::Matx33d kK(600, 0, 320, 0, 600, 240, 0, 0, 1);
inline constexpr int kWidth = 640, kHeight = 480;
// graf1.png is 800 x 640 px; the target is 0.8 x 0.64 m, so 1 mm per template pixel.
inline constexpr double kTargetW = 0.8, kTargetH = 0.64;

inline void write_intrinsics(const std::string& path) {
  write_bytes(path,
              "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
              "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
              "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n");
}

/// Camera-from-target pose from intrinsic x-y-z rotations (deg) and a translation (m).
inline Eigen::Isometry3d pose(double rx_deg, double ry_deg, double rz_deg, double tx, double ty, double tz) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rx_deg * M_PI / 180, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(ry_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rz_deg * M_PI / 180, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(tx, ty, tz);
  return T;
}

/// The target seen from `T` (camera from target): image = K [r1 r2 t] S template, S taking
/// template pixels to target metres about its centre (x right, y down: the estimator's frame).
/// The ground truth is this pose, chosen by hand; nothing here comes from the estimator.
inline cv::Mat render(const cv::Mat& tmpl, const Eigen::Isometry3d& T, int background = 120) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  const cv::Matx33d Rt(R(0, 0), R(0, 1), t.x(), R(1, 0), R(1, 1), t.y(), R(2, 0), R(2, 1), t.z());
  const double s = kTargetW / tmpl.cols;
  const cv::Matx33d S(s, 0, -kTargetW / 2, 0, kTargetH / tmpl.rows, -kTargetH / 2, 0, 0, 1);
  cv::Mat view(kHeight, kWidth, CV_8UC1, cv::Scalar(background));
  cv::warpPerspective(tmpl, view, kK * Rt * S, view.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  return view;
}

/// One row of the pose-file CSV (sequence,t_capture_ns,latency_ns,status,quality,parent,child,x,y,z,qw,qx,qy,qz,...).
struct CsvPose {
  std::uint64_t sequence = 0;
  std::int64_t t_capture_ns = 0;
  std::string status, parent, child;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

inline std::vector<CsvPose> read_pose_csv(const std::string& path) {
  std::vector<CsvPose> rows;
  std::istringstream in(read_bytes(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 14) continue;
    CsvPose p;
    p.sequence = std::stoull(f[0]);
    p.t_capture_ns = std::stoll(f[1]);
    p.status = f[3];
    p.parent = f[5];
    p.child = f[6];
    p.T.translation() = Eigen::Vector3d(std::stod(f[7]), std::stod(f[8]), std::stod(f[9]));
    p.T.linear() = Eigen::Quaterniond(std::stod(f[10]), std::stod(f[11]), std::stod(f[12]), std::stod(f[13])).normalized().toRotationMatrix();
    rows.push_back(p);
  }
  return rows;
}

/// Rotation between two poses (deg).
inline double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

/// The planar-target estimator section for graf1 at `template_path`, intrinsics at `k_yaml`.
inline std::string planar_target_yaml(const std::string& template_path, const std::string& k_yaml, bool tracking = true) {
  return "estimator:\n  kind: planar-target\n  input: cam\n  planar_target:\n    template: " + template_path +
         "\n    target_size_m: [0.8, 0.64]\n    intrinsics: " + k_yaml + "\n    tracking: " + (tracking ? "true" : "false") + "\n";
}

}  // namespace edgepose::test::camera
