// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <numbers>

#include "edgepose/codec/pose_fields.hpp"

namespace edgepose::codec {
namespace {

using core::RotationConvention;

Eigen::Isometry3d sample_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.5, -1.25, 2.0);
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(PoseFields, MillimetresAndDegreesByHand) {
  const PoseFields f = to_fields(sample_pose(), {RotationConvention::intrinsic_zyx, LengthUnit::mm, AngleUnit::deg});
  ASSERT_EQ(f.count, 6u);
  EXPECT_DOUBLE_EQ(f.values[0], 500.0);
  EXPECT_DOUBLE_EQ(f.values[1], -1250.0);
  EXPECT_DOUBLE_EQ(f.values[2], 2000.0);
  EXPECT_NEAR(f.values[3], 90.0, 1e-12);  // U: yaw about Z
  EXPECT_NEAR(f.values[4], 0.0, 1e-12);
  EXPECT_NEAR(f.values[5], 0.0, 1e-12);
}

TEST(PoseFields, QuaternionIgnoresAngleUnit) {
  const PoseFields f = to_fields(sample_pose(), {RotationConvention::quaternion_wxyz, LengthUnit::m, AngleUnit::deg});
  ASSERT_EQ(f.count, 7u);
  EXPECT_DOUBLE_EQ(f.values[0], 0.5);
  EXPECT_NEAR(f.values[3], std::sqrt(0.5), 1e-12);  // w
  EXPECT_NEAR(f.values[6], std::sqrt(0.5), 1e-12);  // z
}

TEST(PoseFields, RoundTripEveryConventionAndUnit) {
  Eigen::Isometry3d T = sample_pose();
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  for (auto c : {RotationConvention::quaternion_wxyz, RotationConvention::rotation_vector, RotationConvention::fixed_xyz,
                 RotationConvention::intrinsic_zyx, RotationConvention::intrinsic_zyz}) {
    for (auto l : {LengthUnit::m, LengthUnit::mm}) {
      for (auto a : {AngleUnit::rad, AngleUnit::deg}) {
        const PoseEncoding e{c, l, a};
        const Eigen::Isometry3d back = from_fields(to_fields(T, e), e);
        EXPECT_TRUE(back.isApprox(T, 1e-12)) << to_string(c) << ' ' << to_string(l) << ' ' << to_string(a);
      }
    }
  }
}

TEST(PoseFields, ParsesUnitNamesAndRejectsOthers) {
  EXPECT_EQ(parse_length_unit("mm"), LengthUnit::mm);
  EXPECT_EQ(parse_angle_unit("rad"), AngleUnit::rad);
  EXPECT_FALSE(parse_length_unit("inch"));
  EXPECT_FALSE(parse_angle_unit("Deg"));
}

}  // namespace
}  // namespace edgepose::codec
