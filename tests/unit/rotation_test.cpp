// SPDX-License-Identifier: Apache-2.0
// Rotation conventions: round trips, hand-checked values, and gimbal lock.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "edgepose/core/rotation.hpp"

namespace edgepose::core {
namespace {

constexpr RotationConvention kAll[] = {RotationConvention::quaternion_wxyz, RotationConvention::rotation_vector,
                                       RotationConvention::fixed_xyz, RotationConvention::intrinsic_zyx,
                                       RotationConvention::intrinsic_zyz};
constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

TEST(Rotation, EveryConventionRoundTripsRandomRotations) {
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Matrix3d R = random_rotation(rng);
    for (RotationConvention c : kAll) {
      const Eigen::Matrix3d back = from_convention(to_convention(R, c), c);
      ASSERT_LT((back - R).norm(), 1e-9) << to_string(c) << " sample " << i;
    }
  }
}

TEST(Rotation, ValuesRoundTripInsideTheirPrincipalRange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> a(-kPi * 0.99, kPi * 0.99);
  std::uniform_real_distribution<double> mid(-kPi / 2 * 0.99, kPi / 2 * 0.99);
  std::uniform_real_distribution<double> tilt(0.01, kPi * 0.99);
  for (int i = 0; i < 500; ++i) {
    const RotationValues zyx{a(rng), mid(rng), a(rng), 0};
    const RotationValues got = to_convention(from_convention(zyx, RotationConvention::intrinsic_zyx), RotationConvention::intrinsic_zyx);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(got[k], zyx[k], 1e-9);
    const RotationValues zyz{a(rng), tilt(rng), a(rng), 0};
    const RotationValues got2 = to_convention(from_convention(zyz, RotationConvention::intrinsic_zyz), RotationConvention::intrinsic_zyz);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(got2[k], zyz[k], 1e-9);
  }
}

TEST(Rotation, EpsonUVWIsYawPitchRollAboutMovingAxes) {
  // U = 90 deg about Z alone turns x onto y.
  const Eigen::Matrix3d R = from_convention({kPi / 2, 0, 0, 0}, RotationConvention::intrinsic_zyx);
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  // U then V: the pitch is about the already-yawed Y axis, i.e. R = Rz(U) Ry(V).
  const Eigen::Matrix3d R2 = from_convention({0.3, 0.2, 0.1, 0}, RotationConvention::intrinsic_zyx);
  const Eigen::Matrix3d expected = rot(Eigen::Vector3d::UnitZ(), 0.3) * rot(Eigen::Vector3d::UnitY(), 0.2) * rot(Eigen::Vector3d::UnitX(), 0.1);
  EXPECT_LT((R2 - expected).norm(), 1e-12);
}

TEST(Rotation, FixedXyzIsIntrinsicZyxWithTheOrderReversed) {
  const RotationValues xyz{0.1, 0.2, 0.3, 0};
  const RotationValues zyx{0.3, 0.2, 0.1, 0};
  EXPECT_LT((from_convention(xyz, RotationConvention::fixed_xyz) - from_convention(zyx, RotationConvention::intrinsic_zyx)).norm(), 1e-12);
}

TEST(Rotation, ZyzIsZThenNewYThenNewZ) {
  const Eigen::Matrix3d R = from_convention({0.4, 0.5, 0.6, 0}, RotationConvention::intrinsic_zyz);
  const Eigen::Matrix3d expected = rot(Eigen::Vector3d::UnitZ(), 0.4) * rot(Eigen::Vector3d::UnitY(), 0.5) * rot(Eigen::Vector3d::UnitZ(), 0.6);
  EXPECT_LT((R - expected).norm(), 1e-12);
}

TEST(Rotation, RotationVectorIsAngleTimesAxis) {
  const Eigen::Matrix3d R = rot(Eigen::Vector3d(0, 0, 1), 0.7);
  const RotationValues v = to_convention(R, RotationConvention::rotation_vector);
  EXPECT_NEAR(v[0], 0, 1e-12);
  EXPECT_NEAR(v[1], 0, 1e-12);
  EXPECT_NEAR(v[2], 0.7, 1e-12);
  EXPECT_EQ(from_convention({0, 0, 0, 0}, RotationConvention::rotation_vector), Eigen::Matrix3d::Identity());
}

TEST(Rotation, QuaternionComesOutWithNonNegativeW) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const RotationValues q = to_convention(random_rotation(rng), RotationConvention::quaternion_wxyz);
    EXPECT_GE(q[0], 0.0);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
  }
}

TEST(Rotation, GimbalLockStillReproducesTheMatrix) {
  for (double v : {kPi / 2, -kPi / 2}) {
    const Eigen::Matrix3d R = from_convention({0.7, v, -0.4, 0}, RotationConvention::intrinsic_zyx);
    const RotationValues got = to_convention(R, RotationConvention::intrinsic_zyx);
    EXPECT_EQ(got[2], 0.0) << "at lock the last angle is 0 and the first absorbs the free rotation";
    EXPECT_LT((from_convention(got, RotationConvention::intrinsic_zyx) - R).norm(), 1e-9);
  }
  for (double b : {0.0, kPi}) {
    const Eigen::Matrix3d R = from_convention({0.7, b, -0.4, 0}, RotationConvention::intrinsic_zyz);
    const RotationValues got = to_convention(R, RotationConvention::intrinsic_zyz);
    EXPECT_EQ(got[2], 0.0);
    EXPECT_LT((from_convention(got, RotationConvention::intrinsic_zyz) - R).norm(), 1e-9);
  }
}

TEST(Rotation, NamesParseBack) {
  for (RotationConvention c : kAll) EXPECT_EQ(parse_rotation_convention(to_string(c)), c);
  EXPECT_FALSE(parse_rotation_convention("euler"));
}

}  // namespace
}  // namespace edgepose::core
