// SPDX-License-Identifier: Apache-2.0
// Hand-eye calibration on synthetic cells whose X (and Z) are chosen by the test: every solver,
// both modes, with and without noise; degenerate pose sets refused; the residuals behave.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "calibrate_hand_eye_poses.hpp"
#include "edgepose/calibrate/hand_eye.hpp"

namespace {

namespace calib = edgepose::calib;
using calib::HandEyeMethod;
using calib::HandEyeMode;
using edgepose::core::Errc;
using edgepose::test::angle_between_deg;
using edgepose::test::distance_mm;
using edgepose::test::make_cell;

struct Case {
  HandEyeMode mode;
  HandEyeMethod method;
};

class HandEyeSolvers : public ::testing::TestWithParam<Case> {};

TEST_P(HandEyeSolvers, RecoverXExactlyWithoutNoise) {
  const auto [mode, method] = GetParam();
  const auto cell = make_cell(mode, 12, 0, 0, 11);
  calib::HandEyeConfig config;
  config.mode = mode;
  config.method = method;
  auto r = calib::calibrate_hand_eye(cell.T_base_gripper, cell.T_cam_target, config);
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_LT(angle_between_deg(r->X, cell.X), 1e-4);
  EXPECT_LT(distance_mm(r->X, cell.X), 1e-3);
  EXPECT_LT(r->residuals.rms_rotation_deg, 1e-4);
  EXPECT_LT(r->residuals.rms_translation_mm, 1e-3);
  EXPECT_EQ(r->residuals.pairs, 12 * 11 / 2);
  if (calib::is_robot_world(method)) {
    EXPECT_LT(angle_between_deg(r->Z, cell.Z), 1e-4);
    EXPECT_LT(distance_mm(r->Z, cell.Z), 1e-3);
  }
}

TEST_P(HandEyeSolvers, RecoverXWithinToleranceUnderNoise) {
  const auto [mode, method] = GetParam();
  // 0.3 mm / 0.1 deg on the camera's target poses, a tenth of it on the robot's: a good PnP.
  const auto cell = make_cell(mode, 20, 0.3, 0.1, 5);
  calib::HandEyeConfig config;
  config.mode = mode;
  config.method = method;
  auto r = calib::calibrate_hand_eye(cell.T_base_gripper, cell.T_cam_target, config);
  ASSERT_TRUE(r) << r.error().message();
  const double dt = distance_mm(r->X, cell.X), dr = angle_between_deg(r->X, cell.X);
  std::printf("%s %s: X error %.3f mm %.4f deg; residual rms %.3f mm %.4f deg (max %.3f mm %.4f deg)\n",
              std::string(calib::to_string(mode)).c_str(), std::string(calib::to_string(method)).c_str(), dt, dr,
              r->residuals.rms_translation_mm, r->residuals.rms_rotation_deg, r->residuals.max_translation_mm,
              r->residuals.max_rotation_deg);
  EXPECT_LT(dr, 0.2);
  // The eye-to-hand camera is ~1.2 m from the flange: a 0.1 deg error is ~2 mm at that lever arm.
  EXPECT_LT(dt, mode == HandEyeMode::eye_in_hand ? 2.0 : 5.0);
  EXPECT_GT(r->residuals.rms_rotation_deg, 0.01);  // the noise shows in the residuals...
  EXPECT_LT(r->residuals.rms_rotation_deg, 0.5);   // ...at its own size
  EXPECT_LT(r->residuals.median_angle_mismatch_deg, 0.3);
}

INSTANTIATE_TEST_SUITE_P(All, HandEyeSolvers,
                         ::testing::Values(Case{HandEyeMode::eye_in_hand, HandEyeMethod::tsai},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::park},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::horaud},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::andreff},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::daniilidis},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::shah},
                                           Case{HandEyeMode::eye_in_hand, HandEyeMethod::li},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::tsai},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::park},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::horaud},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::andreff},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::daniilidis},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::shah},
                                           Case{HandEyeMode::eye_to_hand, HandEyeMethod::li}),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           std::string s = std::string(calib::to_string(p.param.mode)) + "_" +
                                           std::string(calib::to_string(p.param.method));
                           for (char& ch : s) ch = ch == '-' ? '_' : ch;
                           return s;
                         });

TEST(HandEye, TheWrongModeShowsInTheResiduals) {
  const auto cell = make_cell(HandEyeMode::eye_to_hand, 12, 0, 0, 2);
  calib::HandEyeConfig config;
  config.mode = HandEyeMode::eye_in_hand;  // wrong
  auto r = calib::calibrate_hand_eye(cell.T_base_gripper, cell.T_cam_target, config);
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_GT(r->residuals.rms_rotation_deg, 1.0);
}

TEST(HandEye, ResidualsGrowWithAnErrorInX) {
  const auto cell = make_cell(HandEyeMode::eye_in_hand, 10, 0, 0, 4);
  const auto exact = calib::hand_eye_residuals(cell.T_base_gripper, cell.T_cam_target, cell.mode, cell.X);
  EXPECT_LT(exact.max_rotation_deg, 1e-6);
  EXPECT_LT(exact.max_translation_mm, 1e-6);
  // 2 mm off in X's translation (X' = Trans(d) X): E = X^-1 A^-1 Trans(-d) A Trans(d) X has no
  // rotation and the translation R_X^T (I - R_A^T) d, of length 2 |d| sin(angle(A)/2) <= 4 mm.
  Eigen::Isometry3d off = cell.X;
  off.translation() += Eigen::Vector3d(2.0, 0, 0);
  const auto r = calib::hand_eye_residuals(cell.T_base_gripper, cell.T_cam_target, cell.mode, off);
  EXPECT_LT(r.max_rotation_deg, 1e-6);
  EXPECT_GT(r.rms_translation_mm, 0.1);
  EXPECT_LE(r.max_translation_mm, 4.0 + 1e-9);
  // Rows of one file shuffled: the motions no longer rotate by the same angles.
  auto shuffled = cell.T_cam_target;
  std::swap(shuffled[0], shuffled[5]);
  std::swap(shuffled[2], shuffled[7]);
  const auto s = calib::hand_eye_residuals(cell.T_base_gripper, shuffled, cell.mode, cell.X);
  EXPECT_GT(s.max_rotation_deg, 1.0);
}

TEST(HandEye, DegenerateInputIsRefused) {
  calib::HandEyeConfig config;
  auto cell = make_cell(HandEyeMode::eye_in_hand, 12, 0, 0, 9);
  // Too few poses.
  {
    auto r = calib::calibrate_hand_eye(std::span(cell.T_base_gripper).first(2), std::span(cell.T_cam_target).first(2), config);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::corrupt_data);
    EXPECT_NE(std::string(r.error().message()).find("2 poses"), std::string::npos) << r.error().message();
  }
  // Counts differ.
  {
    auto r = calib::calibrate_hand_eye(cell.T_base_gripper, std::span(cell.T_cam_target).first(11), config);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::invalid_argument);
  }
  // The flange only turns about the base's Z (a SCARA-like motion): every motion axis is parallel.
  {
    std::vector<Eigen::Isometry3d> G, C;
    const Eigen::Isometry3d work = edgepose::test::pose(500, 0, 400, 3.14159265358979323846, 0, 0);
    for (int i = 0; i < 8; ++i) {
      Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
      g.linear() = Eigen::AngleAxisd(0.15 * i, Eigen::Vector3d::UnitZ()) * work.linear();
      g.translation() = Eigen::Vector3d(500 + 20 * i, 10.0 * i * i, 400 - 5 * i);
      G.push_back(g);
      C.push_back(cell.X.inverse() * g.inverse() * cell.Z);
    }
    auto r = calib::calibrate_hand_eye(G, C, config);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::corrupt_data);
    EXPECT_NE(std::string(r.error().message()).find("about one axis"), std::string::npos) << r.error().message();
  }
  // Rotations too small: the flange translates with only 1 deg of wobble.
  {
    std::vector<Eigen::Isometry3d> G, C;
    for (int i = 0; i < 8; ++i) {
      const double w = 0.5 * 3.14159265358979323846 / 180.0;
      const Eigen::Isometry3d g = edgepose::test::pose(400 + 30 * i, -50 + 17 * i, 400, 3.14159265358979323846 + (i % 2 ? w : -w),
                                                       (i % 3 - 1) * w, 0);
      G.push_back(g);
      C.push_back(cell.X.inverse() * g.inverse() * cell.Z);
    }
    auto r = calib::calibrate_hand_eye(G, C, config);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, Errc::corrupt_data);
    EXPECT_NE(std::string(r.error().message()).find("largest relative robot rotation"), std::string::npos)
        << r.error().message();
  }
}

TEST(HandEye, NamesParseBothWays) {
  for (HandEyeMethod m : {HandEyeMethod::tsai, HandEyeMethod::park, HandEyeMethod::horaud, HandEyeMethod::andreff,
                          HandEyeMethod::daniilidis, HandEyeMethod::shah, HandEyeMethod::li}) {
    EXPECT_EQ(calib::parse_hand_eye_method(calib::to_string(m)), m);
  }
  EXPECT_EQ(calib::parse_hand_eye_mode("eye-to-hand"), HandEyeMode::eye_to_hand);
  EXPECT_FALSE(calib::parse_hand_eye_mode("eye_in_hand"));
  EXPECT_FALSE(calib::parse_hand_eye_method("TSAI"));
}

}  // namespace
