// SPDX-License-Identifier: Apache-2.0
// The hand-eye pose CSV: hand-derived rotations for each convention, comments and a header
// skipped, bad rows refused with their line number; and HE.yaml written and read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <unistd.h>

#include "edgepose/calibrate/hand_eye_file.hpp"
#include "edgepose/calibrate/pose_csv.hpp"

namespace {

namespace calib = edgepose::calib;
using edgepose::core::Errc;
using edgepose::core::RotationConvention;

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("edgepose_calib_csv_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Rz(90 deg) written by hand: x -> y, y -> -x.
const Eigen::Matrix3d kRz90 = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished();

TEST(CalibratePoseCsv, ParsesEachConventionToTheHandDerivedRotation) {
  struct Row {
    RotationConvention conv;
    bool degrees;
    const char* text;
  };
  // Each row is Rz(90) with the translation (100, -20.5, 300) mm.
  const Row rows[] = {
      {RotationConvention::intrinsic_zyx, true, "100,-20.5,300,90,0,0"},   // Epson U=90
      {RotationConvention::fixed_xyz, true, "100, -20.5, 300, 0, 0, 90"},  // c about fixed Z
      {RotationConvention::intrinsic_zyz, true, "100,-20.5,300,90,0,0"},
      {RotationConvention::rotation_vector, false, "100,-20.5,300,0,0,1.5707963267948966"},
      {RotationConvention::rotation_vector, true, "100,-20.5,300,0,0,90"},
      {RotationConvention::quaternion_wxyz, true, "+100,-20.5,300,0.70710678118654752,0,0,0.70710678118654752"},
      {RotationConvention::quaternion_wxyz, true, "100,-20.5,300,2,0,0,2"},  // normalised first
  };
  for (const auto& r : rows) {
    auto poses = calib::parse_pose_csv(r.text, "t.csv", {r.conv, r.degrees});
    ASSERT_TRUE(poses) << r.text << ": " << poses.error().message();
    ASSERT_EQ(poses->size(), 1u);
    EXPECT_LT(((*poses)[0].linear() - kRz90).norm(), 1e-12) << r.text;
    EXPECT_EQ((*poses)[0].translation(), Eigen::Vector3d(100, -20.5, 300)) << r.text;
  }
}

TEST(CalibratePoseCsv, SkipsCommentsBlankLinesAndOneHeaderRow) {
  const char* text =
      "# robot poses from the Epson pendant\r\n"
      "x_mm,y_mm,z_mm,u_deg,v_deg,w_deg\r\n"
      "\n"
      "1,2,3,0,0,0\r\n"
      "  # another comment\n"
      "4,5,6,0,90,0";  // no final newline
  auto poses = calib::parse_pose_csv(text, "r.csv", {});
  ASSERT_TRUE(poses) << poses.error().message();
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_EQ((*poses)[1].translation(), Eigen::Vector3d(4, 5, 6));
  // V = 90 deg about Y': z -> x... Ry(90) maps x to -z (hand: Ry = [c 0 s; 0 1 0; -s 0 c]).
  EXPECT_NEAR((*poses)[1].linear()(2, 0), -1.0, 1e-12);
}

TEST(CalibratePoseCsv, BadRowsAreRefusedWithTheirLineNumber) {
  struct Bad {
    const char* text;
    const char* expect;
  };
  const Bad cases[] = {
      {"x,y,z,u,v,w\n1,2,3,0,0,0\n1,2,3,0,0\n", "r.csv:3: expected 6 columns"},
      {"1,2,3,0,0,0\n1,2,3,0,0,0,7\n", "r.csv:2: expected 6 columns"},
      {"1,2,3,0,0,0\n\n# c\n1,2,x3,0,0,0\n", "r.csv:4: column 3 'x3' is not a finite number"},
      {"1,2,3,0,0,0\n1,2,3,0,nan,0\n", "r.csv:2: column 5"},
      {"1,2,3,0,0,0\n1,2,3,0,,0\n", "r.csv:2: column 5 ''"},
      {"1,2,3,0,0,0\nx,y,z,u,v,w\n", "r.csv:2: column 1"},  // a second header is a bad row
      {"1,2,3,1e999,0,0\n", "r.csv:1: column 4"},
  };
  for (const auto& c : cases) {
    auto r = calib::parse_pose_csv(c.text, "r.csv", {});
    ASSERT_FALSE(r) << c.text;
    EXPECT_EQ(r.error().code, Errc::corrupt_data);
    EXPECT_NE(std::string(r.error().message()).find(c.expect), std::string::npos) << r.error().message();
  }
  auto q = calib::parse_pose_csv("1,2,3,0,0,0,0\n", "q.csv", {RotationConvention::quaternion_wxyz, true});
  ASSERT_FALSE(q);
  EXPECT_NE(std::string(q.error().message()).find("q.csv:1: quaternion is zero"), std::string::npos);
  auto empty = calib::parse_pose_csv("# nothing\nx,y,z,u,v,w\n", "e.csv", {});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().code, Errc::truncated);
  auto missing = calib::read_pose_csv(scratch("none.csv").c_str(), {});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
}

TEST(CalibrateHandEyeFile, WritesTInMetresAndReadsItBack) {
  calib::HandEyeResult r;
  r.X.linear() = kRz90;
  r.X.translation() = Eigen::Vector3d(450, -600, 900);  // mm
  r.residuals.pairs = 45;
  r.residuals.rms_translation_mm = 0.4;
  r.residuals.rms_rotation_deg = 0.05;
  calib::HandEyeConfig config;
  config.mode = calib::HandEyeMode::eye_to_hand;
  const std::string path = scratch("HE.yaml");
  ASSERT_TRUE(calib::write_hand_eye(path.c_str(), r, config, 10, {}));
  {
    cv::FileStorage fs(path, cv::FileStorage::READ);  // the file itself, not our reader
    cv::Mat T;
    fs["T"] >> T;
    ASSERT_EQ(T.rows, 4);
    EXPECT_DOUBLE_EQ(T.at<double>(0, 3), 0.45);
    EXPECT_DOUBLE_EQ(T.at<double>(2, 3), 0.9);
    EXPECT_DOUBLE_EQ(T.at<double>(0, 1), -1.0);
    EXPECT_EQ(static_cast<std::string>(fs["T_name"]), "T_base_cam");
    EXPECT_EQ(static_cast<std::string>(fs["mode"]), "eye-to-hand");
    EXPECT_EQ(static_cast<int>(fs["residual_pairs"]), 45);
    EXPECT_DOUBLE_EQ(static_cast<double>(fs["rms_translation_mm"]), 0.4);
  }
  auto back = calib::read_hand_eye(path.c_str());
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(back->mode, calib::HandEyeMode::eye_to_hand);
  EXPECT_LT((back->T.linear() - kRz90).norm(), 1e-15);
  EXPECT_LT((back->T.translation() - Eigen::Vector3d(0.45, -0.6, 0.9)).norm(), 1e-15);
}

TEST(CalibrateHandEyeFile, BrokenFilesGetClearErrors) {
  const std::string head = "%YAML:1.0\n---\n";
  const std::string T4 = "T: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ 1., 0., 0., 0.1, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]\n";
  struct Bad {
    const char* name;
    std::string text;
    const char* expect;
  };
  const Bad cases[] = {
      {"nomode.yaml", head + T4, "mode missing"},
      {"badmode.yaml", head + "mode: eye-on-hand\n" + T4, "mode must be"},
      {"noT.yaml", head + "mode: eye-to-hand\n", "T missing"},
      {"T3.yaml", head + "mode: eye-to-hand\nT: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n",
       "T is 3x3, expected 4x4"},
      {"skew.yaml", head + "mode: eye-in-hand\nT: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ 1., 0.1, 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]\n",
       "not orthonormal"},
      {"row.yaml", head + "mode: eye-in-hand\nT: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 1., 1. ]\n",
       "bottom row"},
  };
  for (const auto& c : cases) {
    const std::string p = scratch(c.name);
    std::ofstream(p) << c.text;
    auto r = calib::read_hand_eye(p.c_str());
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().code, Errc::corrupt_data);
    EXPECT_NE(std::string(r.error().message()).find(c.expect), std::string::npos) << c.name << ": " << r.error().message();
  }
  auto missing = calib::read_hand_eye(scratch("none.yaml").c_str());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
}

}  // namespace
