// SPDX-License-Identifier: Apache-2.0
#include "edgepose/core/rotation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace edgepose::core {

namespace {

constexpr double kGimbalEps = 1e-9;

Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// R = Rz(u) Ry(v) Rx(w). Expanding: R20 = -sin v, R21 = cos v sin w, R22 = cos v cos w,
// R10 = sin u cos v, R00 = cos u cos v. At cos v = 0 only u - w (or u + w) is observable;
// put it all in u.
RotationValues zyx_angles(const Eigen::Matrix3d& R) {
  const double sv = std::clamp(-R(2, 0), -1.0, 1.0);
  const double v = std::asin(sv);
  const double cv = std::hypot(R(0, 0), R(1, 0));
  if (cv > kGimbalEps) {
    return {std::atan2(R(1, 0), R(0, 0)), v, std::atan2(R(2, 1), R(2, 2)), 0};
  }
  // cos v = 0: R01 = -sin(u -/+ w) ..., choose w = 0, then R = Rz(u) Ry(v): R11 = cos u, R01 = -sin u.
  return {std::atan2(-R(0, 1), R(1, 1)), v, 0, 0};
}

// R = Rz(a) Ry(b) Rz(c): R22 = cos b, R02 = cos a sin b, R12 = sin a sin b,
// R20 = -sin b cos c, R21 = sin b sin c.
RotationValues zyz_angles(const Eigen::Matrix3d& R) {
  const double b = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  if (std::sin(b) > kGimbalEps) {
    return {std::atan2(R(1, 2), R(0, 2)), b, std::atan2(R(2, 1), -R(2, 0)), 0};
  }
  // b = 0: R = Rz(a + c); b = pi: R = Rz(a - c) * diag(-1, 1, -1)... with c = 0 both give
  // R00 = cos a * cos b, R10 = sin a * cos b, so a = atan2(R10 * cos b, R00 * cos b).
  const double cb = R(2, 2) > 0 ? 1.0 : -1.0;
  return {std::atan2(R(1, 0) * cb, R(0, 0) * cb), b, 0, 0};
}

}  // namespace

std::string_view to_string(RotationConvention c) noexcept {
  switch (c) {
    case RotationConvention::quaternion_wxyz: return "quaternion_wxyz";
    case RotationConvention::rotation_vector: return "rotation_vector";
    case RotationConvention::fixed_xyz: return "fixed_xyz";
    case RotationConvention::intrinsic_zyx: return "intrinsic_zyx";
    case RotationConvention::intrinsic_zyz: return "intrinsic_zyz";
  }
  return "unknown";
}

std::optional<RotationConvention> parse_rotation_convention(std::string_view name) noexcept {
  for (auto c : {RotationConvention::quaternion_wxyz, RotationConvention::rotation_vector,
                 RotationConvention::fixed_xyz, RotationConvention::intrinsic_zyx,
                 RotationConvention::intrinsic_zyz}) {
    if (to_string(c) == name) return c;
  }
  return std::nullopt;
}

RotationValues to_convention(const Eigen::Matrix3d& R, RotationConvention c) noexcept {
  switch (c) {
    case RotationConvention::quaternion_wxyz: {
      Eigen::Quaterniond q(R);
      q.normalize();
      if (q.w() < 0) q.coeffs() *= -1;  // one of the two equal quaternions, for determinism
      return {q.w(), q.x(), q.y(), q.z()};
    }
    case RotationConvention::rotation_vector: {
      const Eigen::AngleAxisd aa(R);
      const Eigen::Vector3d v = aa.axis() * aa.angle();
      return {v.x(), v.y(), v.z(), 0};
    }
    case RotationConvention::fixed_xyz: {
      // Rz(c) Ry(b) Rx(a) is intrinsic ZY'X'' with (u, v, w) = (c, b, a).
      const RotationValues zyx = zyx_angles(R);
      return {zyx[2], zyx[1], zyx[0], 0};
    }
    case RotationConvention::intrinsic_zyx: return zyx_angles(R);
    case RotationConvention::intrinsic_zyz: return zyz_angles(R);
  }
  return {};
}

Eigen::Matrix3d from_convention(const RotationValues& v, RotationConvention c) noexcept {
  switch (c) {
    case RotationConvention::quaternion_wxyz:
      return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized().toRotationMatrix();
    case RotationConvention::rotation_vector: {
      const Eigen::Vector3d r(v[0], v[1], v[2]);
      const double angle = r.norm();
      if (angle < 1e-15) return Eigen::Matrix3d::Identity();
      return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
    }
    case RotationConvention::fixed_xyz: return rz(v[2]) * ry(v[1]) * rx(v[0]);
    case RotationConvention::intrinsic_zyx: return rz(v[0]) * ry(v[1]) * rx(v[2]);
    case RotationConvention::intrinsic_zyz: return rz(v[0]) * ry(v[1]) * rz(v[2]);
  }
  return Eigen::Matrix3d::Identity();
}

}  // namespace edgepose::core
