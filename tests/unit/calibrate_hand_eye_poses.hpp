// SPDX-License-Identifier: Apache-2.0
/// Synthetic robot cells for hand-eye tests: robot flange poses around a working pose and the
/// target poses a camera sees for a known X (and Z), with optional noise on both.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "edgepose/calibrate/hand_eye.hpp"

namespace edgepose::test {

inline Eigen::Isometry3d pose(double x, double y, double z, double rx, double ry, double rz) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

struct SyntheticCell {
  calib::HandEyeMode mode = calib::HandEyeMode::eye_in_hand;
  Eigen::Isometry3d X;  ///< T_gripper_cam or T_base_cam (mm)
  Eigen::Isometry3d Z;  ///< T_base_target or T_gripper_target (mm)
  std::vector<Eigen::Isometry3d> T_base_gripper, T_cam_target;
};

/// `n` stops; `noise_mm` / `noise_deg`: 1-sigma Gaussian noise added to the target poses (the
/// camera's PnP) and a tenth of it to the robot poses (robot repeatability).
inline SyntheticCell make_cell(calib::HandEyeMode mode, int n, double noise_mm, double noise_deg, unsigned seed) {
  SyntheticCell c;
  c.mode = mode;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const double rad = 3.14159265358979323846 / 180.0;
  auto jitter = [&](const Eigen::Isometry3d& T, double mm, double deg) {
    return T * pose(mm * g(rng), mm * g(rng), mm * g(rng), deg * rad * g(rng), deg * rad * g(rng), deg * rad * g(rng));
  };
  // Flange pointing down over the table at (500, 0, 400) mm.
  const Eigen::Isometry3d work = pose(500, 0, 400, 3.14159265358979323846, 0, 0);
  if (mode == calib::HandEyeMode::eye_in_hand) {
    c.X = pose(32.0, -41.5, 85.0, 0.03, -0.05, 1.58);           // camera on the flange
    c.Z = pose(520.0, 35.0, 0.0, 0.01, -0.02, 0.4);             // target on the table
  } else {
    c.X = pose(450.0, -600.0, 900.0, 3.0, 0.35, 2.2);           // camera on a post looking at the cell
    c.Z = pose(5.0, -10.0, 60.0, 0.05, 0.02, -0.3);             // target held by the flange
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d G = work * pose(120 * u(rng), 120 * u(rng), 80 * u(rng), 0.45 * u(rng), 0.45 * u(rng), 0.8 * u(rng));
    // eye-in-hand: T_cam_target = X^-1 G^-1 Z; eye-to-hand: T_cam_target = X^-1 G Z.
    const Eigen::Isometry3d C = mode == calib::HandEyeMode::eye_in_hand ? c.X.inverse() * G.inverse() * c.Z
                                                                        : c.X.inverse() * G * c.Z;
    c.T_base_gripper.push_back(noise_mm > 0 ? jitter(G, noise_mm / 10, noise_deg / 10) : G);
    c.T_cam_target.push_back(noise_mm > 0 ? jitter(C, noise_mm, noise_deg) : C);
  }
  return c;
}

/// Rotation angle (deg) and translation distance (mm) between two poses.
inline double angle_between_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return calib::rotation_angle_deg((a.inverse() * b).linear());
}
inline double distance_mm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace edgepose::test
