// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/mavlink_pose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edgepose/core/rotation.hpp"

namespace edgepose::codec::mavlink {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

Eigen::Matrix3d flu_to_frd_axes() noexcept { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

Eigen::Isometry3d flu_to_frd(const Eigen::Isometry3d& T_world_body_flu) noexcept {
  const Eigen::Matrix3d F = flu_to_frd_axes();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = F * T_world_body_flu.linear() * F;
  T.translation() = F * T_world_body_flu.translation();
  return T;
}

Matrix6d covariance_flu_to_frd(const Matrix6d& covariance_flu) noexcept {
  Matrix6d J = Matrix6d::Zero();
  J.topLeftCorner<3, 3>() = flu_to_frd_axes();
  J.bottomRightCorner<3, 3>() = flu_to_frd_axes();
  return J * covariance_flu * J.transpose();
}

std::array<float, 21> upper_triangle(const Matrix6d& covariance) noexcept {
  std::array<float, 21> out{};
  if (std::isnan(covariance(0, 0))) {
    out[0] = kNaN;  // common.xml: "If unknown, assign NaN value to first element in the array"
    return out;
  }
  std::size_t k = 0;
  for (int row = 0; row < 6; ++row) {
    for (int col = row; col < 6; ++col) out[k++] = static_cast<float>(covariance(row, col));
  }
  return out;
}

std::uint64_t time_usec(std::int64_t t_capture_ns) noexcept {
  return t_capture_ns <= 0 ? 0 : static_cast<std::uint64_t>(t_capture_ns / 1000);
}

std::int8_t quality_percent(float quality) noexcept {
  if (!(quality > 0.0F)) return 0;  // also NaN
  return static_cast<std::int8_t>(std::lround(std::min(quality, 1.0F) * 100.0F));
}

Odometry to_odometry(const core::PoseMsg& pose, std::uint8_t reset_counter, std::uint8_t estimator_type) noexcept {
  const Eigen::Isometry3d T = flu_to_frd(pose.T_parent_child);
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation; w >= 0 as PoseFields does
  Odometry m;
  m.time_usec = time_usec(pose.t_capture_ns);
  m.frame_id = kMavFrameLocalFrd;
  m.child_frame_id = kMavFrameBodyFrd;
  m.x = static_cast<float>(T.translation().x());
  m.y = static_cast<float>(T.translation().y());
  m.z = static_cast<float>(T.translation().z());
  m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  m.vx = m.vy = m.vz = kNaN;  // no velocity estimate: NaN tells the autopilot not to fuse it
  m.rollspeed = m.pitchspeed = m.yawspeed = kNaN;
  m.pose_covariance = upper_triangle(pose.has_covariance() ? covariance_flu_to_frd(pose.covariance) : pose.covariance);
  m.velocity_covariance = {};
  m.velocity_covariance[0] = kNaN;
  m.reset_counter = reset_counter;
  m.estimator_type = estimator_type;
  m.quality = quality_percent(pose.quality);
  return m;
}

VisionPositionEstimate to_vision_position_estimate(const core::PoseMsg& pose, std::uint8_t reset_counter) noexcept {
  const Eigen::Isometry3d T = flu_to_frd(pose.T_parent_child);
  // intrinsic_zyx gives (u, v, w) with R = Rz(u) Ry(v) Rx(w): (yaw, pitch, roll).
  const core::RotationValues ypr = core::to_convention(T.linear(), core::RotationConvention::intrinsic_zyx);
  VisionPositionEstimate m;
  m.usec = time_usec(pose.t_capture_ns);
  m.x = static_cast<float>(T.translation().x());
  m.y = static_cast<float>(T.translation().y());
  m.z = static_cast<float>(T.translation().z());
  m.yaw = static_cast<float>(ypr[0]);
  m.pitch = static_cast<float>(ypr[1]);
  m.roll = static_cast<float>(ypr[2]);
  m.covariance = upper_triangle(pose.has_covariance() ? covariance_flu_to_frd(pose.covariance) : pose.covariance);
  m.reset_counter = reset_counter;
  return m;
}

}  // namespace edgepose::codec::mavlink
