// SPDX-License-Identifier: Apache-2.0
// The simulated cell's camera, block and frames (docs/binpick-sim.md, "Frames").
#include "edgepose/binpick_sim/cell_model.hpp"

#include <cmath>

#include "edgepose/core/rotation.hpp"

namespace edgepose::binpick_sim {

namespace {
constexpr double kDegPerRad = 57.29577951308232;
}  // namespace

CameraModel CameraModel::basler_aca3800_half(double k1, double k2) noexcept {
  // Datasheet: 3840 x 2748 active pixels of 1.67 um; 2 x 2 binning gives 3.34 um pixels.
  constexpr double kPixelMm = 2 * 0.00167;
  constexpr double kFocalMm = 12.0;
  CameraModel c;
  c.width = 1920;
  c.height = 1374;
  c.fx = c.fy = kFocalMm / kPixelMm;
  c.cx = (c.width - 1) / 2.0;
  c.cy = (c.height - 1) / 2.0;
  c.k1 = k1;
  c.k2 = k2;
  return c;
}

Eigen::Vector2d CameraModel::project(const Eigen::Vector3d& p_cam) const noexcept {
  const double x = p_cam.x() / p_cam.z();
  const double y = p_cam.y() / p_cam.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;  // OpenCV's distortion model, radial part
  return {fx * x * radial + cx, fy * y * radial + cy};
}

Eigen::Vector2d CameraModel::normalised(double u, double v) const noexcept {
  const double xd = (u - cx) / fx;
  const double yd = (v - cy) / fy;
  double x = xd;
  double y = yd;
  if (k1 == 0.0 && k2 == 0.0) return {x, y};
  for (int i = 0; i < 8; ++i) {  // x = xd / radial(x): contraction for mild distortion
    const double r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    x = xd / radial;
    y = yd / radial;
  }
  return {x, y};
}

std::array<Eigen::Vector3d, 8> BlockGeometry::corners_mm() const noexcept {
  const Eigen::Vector3d h = half_extents_mm();
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[static_cast<std::size_t>(i)] = {(i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()};
  }
  return c;
}

BlockPose canonical_pose(const BlockPose& p) noexcept {
  BlockPose q = p;
  double u = std::remainder(p.u_deg, 360.0);  // (-180, 180]
  bool flipped = false;
  if (u >= 90.0) {
    u -= 180.0;
    flipped = true;
  } else if (u < -90.0) {
    u += 180.0;
    flipped = true;
  }
  q.u_deg = u;
  if (flipped) {
    q.v_deg = -p.v_deg;
    q.w_deg = -p.w_deg;
  }
  return q;
}

Eigen::Isometry3d stage_from_block(const BlockPose& p) noexcept {
  const core::RotationValues uvw{p.u_deg / kDegPerRad, p.v_deg / kDegPerRad, p.w_deg / kDegPerRad, 0.0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = core::from_convention(uvw, core::RotationConvention::intrinsic_zyx);
  T.translation() = Eigen::Vector3d(p.x_mm, p.y_mm, p.z_mm);
  return T;
}

BlockPose pose_from_stage_block(const Eigen::Isometry3d& T) noexcept {
  const core::RotationValues uvw = core::to_convention(T.linear(), core::RotationConvention::intrinsic_zyx);
  BlockPose p;
  p.x_mm = T.translation().x();
  p.y_mm = T.translation().y();
  p.z_mm = T.translation().z();
  p.u_deg = uvw[0] * kDegPerRad;
  p.v_deg = uvw[1] * kDegPerRad;
  p.w_deg = uvw[2] * kDegPerRad;
  return canonical_pose(p);
}

Eigen::Isometry3d camera_from_stage(double camera_height_mm) noexcept {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  T.translation() = Eigen::Vector3d(0.0, 0.0, camera_height_mm);
  return T;
}

}  // namespace edgepose::binpick_sim
