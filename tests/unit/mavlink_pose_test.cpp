// SPDX-License-Identifier: Apache-2.0
// PoseMsg (FLU) -> ODOMETRY / VISION_POSITION_ESTIMATE (FRD), on hand-built poses whose FRD
// values follow from the geometry: a yaw to the left is a negative FRD yaw, up is negative z.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "edgepose/codec/mavlink_pose.hpp"

namespace edgepose::codec::mavlink {
namespace {

constexpr double kPi = std::numbers::pi;

core::PoseMsg pose_with(const Eigen::Matrix3d& R_flu, const Eigen::Vector3d& t_flu) {
  core::PoseMsg p;
  p.status = core::PoseStatus::ok;
  p.T_parent_child.linear() = R_flu;
  p.T_parent_child.translation() = t_flu;
  p.t_capture_ns = 5'000'000'123;
  p.quality = 0.9F;
  return p;
}

Eigen::Matrix3d rot(double angle, const Eigen::Vector3d& axis) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

TEST(MavlinkPose, AYawToTheLeftIsANegativeFrdYawAndUpIsNegativeZ) {
  const double yaw = 30.0 * kPi / 180.0;
  const core::PoseMsg p = pose_with(rot(yaw, Eigen::Vector3d::UnitZ()), {1, 2, 3});  // 2 m left, 3 m up
  const VisionPositionEstimate v = to_vision_position_estimate(p, 0);
  EXPECT_FLOAT_EQ(v.x, 1.0F);
  EXPECT_FLOAT_EQ(v.y, -2.0F) << "left is negative y in FRD";
  EXPECT_FLOAT_EQ(v.z, -3.0F) << "up is negative z in FRD";
  EXPECT_NEAR(v.yaw, -yaw, 1e-6);
  EXPECT_NEAR(v.roll, 0.0, 1e-6);
  EXPECT_NEAR(v.pitch, 0.0, 1e-6);
  const Odometry o = to_odometry(p, 0, kMavEstimatorTypeLidar);
  // Rotation about +z(down) by -30 deg: q = (cos 15, 0, 0, -sin 15).
  EXPECT_NEAR(o.q[0], std::cos(yaw / 2), 1e-6);
  EXPECT_NEAR(o.q[1], 0.0, 1e-6);
  EXPECT_NEAR(o.q[2], 0.0, 1e-6);
  EXPECT_NEAR(o.q[3], -std::sin(yaw / 2), 1e-6);
  EXPECT_FLOAT_EQ(o.y, -2.0F);
  EXPECT_FLOAT_EQ(o.z, -3.0F);
}

TEST(MavlinkPose, NoseDownIsNegativeFrdPitchAndRollKeepsItsSign) {
  // FLU: +0.2 rad about y (left) turns x toward -z: nose down. FRD pitch is positive nose up.
  const VisionPositionEstimate pitch = to_vision_position_estimate(pose_with(rot(0.2, Eigen::Vector3d::UnitY()), {0, 0, 0}), 0);
  EXPECT_NEAR(pitch.pitch, -0.2, 1e-6);
  EXPECT_NEAR(pitch.yaw, 0.0, 1e-6);
  // FLU: +0.3 rad about x lifts the left side (right side down); FRD roll +0.3 is right side down too.
  const VisionPositionEstimate roll = to_vision_position_estimate(pose_with(rot(0.3, Eigen::Vector3d::UnitX()), {0, 0, 0}), 0);
  EXPECT_NEAR(roll.roll, 0.3, 1e-6);
  EXPECT_NEAR(roll.pitch, 0.0, 1e-6);
}

TEST(MavlinkPose, FrdTransformMapsPointsAsTheFluOneDoes) {
  // For any point given in FRD body axes: express it in FLU (F p), apply the FLU pose, go back
  // to FRD world axes (F again). flu_to_frd must give the same point.
  const Eigen::Matrix3d R = rot(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized());
  const core::PoseMsg p = pose_with(R, {4, -1, 2.5});
  const Eigen::Matrix3d F = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Isometry3d T = flu_to_frd(p.T_parent_child);
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.2, -3, 7), Eigen::Vector3d(-1, 1, 1)}) {
    EXPECT_TRUE((T * q).isApprox(F * (p.T_parent_child * (F * q)), 1e-12));
  }
  // The Euler angles sent rebuild the FRD rotation as Rz(yaw) Ry(pitch) Rx(roll).
  const VisionPositionEstimate v = to_vision_position_estimate(p, 0);
  const Eigen::Matrix3d rebuilt = rot(v.yaw, Eigen::Vector3d::UnitZ()) * rot(v.pitch, Eigen::Vector3d::UnitY()) * rot(v.roll, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(rebuilt.isApprox(T.linear(), 1e-6));
  const Odometry o = to_odometry(p, 0, 0);
  const Eigen::Quaterniond q(o.q[0], o.q[1], o.q[2], o.q[3]);
  EXPECT_TRUE(q.toRotationMatrix().isApprox(T.linear(), 1e-6));
  EXPECT_GE(o.q[0], 0.0F);
}

TEST(MavlinkPose, CovarianceFlipsTheSignOfTermsCouplingOneFlippedAxis) {
  core::PoseMsg p = pose_with(Eigen::Matrix3d::Identity(), {0, 0, 0});
  p.covariance = Matrix6d::Zero();
  p.covariance.diagonal() << 1, 2, 3, 4, 5, 6;
  p.covariance(0, 1) = p.covariance(1, 0) = 0.5;   // x-y: y flips -> negative
  p.covariance(1, 2) = p.covariance(2, 1) = 0.25;  // y-z: both flip -> unchanged
  p.covariance(0, 5) = p.covariance(5, 0) = 0.1;   // x-yaw: yaw flips -> negative
  p.covariance(3, 4) = p.covariance(4, 3) = 0.05;  // roll-pitch: pitch flips -> negative
  const Odometry o = to_odometry(p, 0, 0);
  // Upper-triangle row-major index of (r, c): row 0 holds 0..5, row 1 holds 6..10, row 2 11..14,
  // row 3 15..17, row 4 18..19, row 5 20.
  EXPECT_FLOAT_EQ(o.pose_covariance[0], 1.0F);
  EXPECT_FLOAT_EQ(o.pose_covariance[1], -0.5F);
  EXPECT_FLOAT_EQ(o.pose_covariance[5], -0.1F);
  EXPECT_FLOAT_EQ(o.pose_covariance[6], 2.0F);
  EXPECT_FLOAT_EQ(o.pose_covariance[7], 0.25F);
  EXPECT_FLOAT_EQ(o.pose_covariance[11], 3.0F);
  EXPECT_FLOAT_EQ(o.pose_covariance[15], 4.0F);
  EXPECT_FLOAT_EQ(o.pose_covariance[16], -0.05F);
  EXPECT_FLOAT_EQ(o.pose_covariance[18], 5.0F);
  EXPECT_FLOAT_EQ(o.pose_covariance[20], 6.0F);
  const VisionPositionEstimate v = to_vision_position_estimate(p, 0);
  EXPECT_EQ(v.covariance, o.pose_covariance);
}

TEST(MavlinkPose, UnknownCovarianceAndVelocityAreNaNFirst) {
  const core::PoseMsg p = pose_with(Eigen::Matrix3d::Identity(), {0, 0, 0});  // covariance all NaN
  ASSERT_FALSE(p.has_covariance());
  const Odometry o = to_odometry(p, 0, 0);
  EXPECT_TRUE(std::isnan(o.pose_covariance[0]));
  EXPECT_EQ(o.pose_covariance[1], 0.0F);
  EXPECT_TRUE(std::isnan(o.velocity_covariance[0]));
  EXPECT_TRUE(std::isnan(o.vx) && std::isnan(o.vy) && std::isnan(o.vz));
  EXPECT_TRUE(std::isnan(o.rollspeed) && std::isnan(o.pitchspeed) && std::isnan(o.yawspeed));
  EXPECT_EQ(o.frame_id, 20) << "MAV_FRAME_LOCAL_FRD";
  EXPECT_EQ(o.child_frame_id, 12) << "MAV_FRAME_BODY_FRD";
}

TEST(MavlinkPose, TimeQualityAndCountersAreCarried) {
  const Odometry o = to_odometry(pose_with(Eigen::Matrix3d::Identity(), {0, 0, 0}), 4, kMavEstimatorTypeVio);
  EXPECT_EQ(o.time_usec, 5'000'000U) << "5'000'000'123 ns";
  EXPECT_EQ(o.quality, 90);
  EXPECT_EQ(o.reset_counter, 4);
  EXPECT_EQ(o.estimator_type, 3);
  EXPECT_EQ(time_usec(-5), 0U);
  EXPECT_EQ(quality_percent(0.855F), 86);
  EXPECT_EQ(quality_percent(1.7F), 100);
  EXPECT_EQ(quality_percent(-0.2F), 0);
  EXPECT_EQ(quality_percent(std::nanf("")), 0);
}

}  // namespace
}  // namespace edgepose::codec::mavlink
