// SPDX-License-Identifier: Apache-2.0
// edgepose calibrate end to end: rendered chessboard PNGs and OpenCV's left*.jpg through
// `calibrate camera` (K.yaml checked with cv::FileStorage), synthetic pose CSVs through
// `calibrate hand-eye` (T against the X the test chose), and the one-line errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "calibrate_chessboard_render.hpp"
#include "calibrate_hand_eye_poses.hpp"
#include "cli_process.hpp"
#include "edgepose/core/rotation.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

// Writes poses as CSV rows: x,y,z mm and Epson U,V,W deg (the core's intrinsic_zyx).
std::string pose_csv(const std::vector<Eigen::Isometry3d>& poses) {
  std::string s = "# x_mm,y_mm,z_mm,u_deg,v_deg,w_deg\nx,y,z,u,v,w\n";
  char buf[200];
  for (const auto& T : poses) {
    const auto r = core::to_convention(T.linear(), core::RotationConvention::intrinsic_zyx);
    const double d = 180.0 / 3.14159265358979323846;
    std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,%.8f,%.8f,%.8f\n", T.translation()(0), T.translation()(1),
                  T.translation()(2), r[0] * d, r[1] * d, r[2] * d);
    s += buf;
  }
  return s;
}

nlohmann::json last_json(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return nlohmann::json::parse(last);
}

TEST(CalibrateCli, CameraFromRenderedViewsWritesTheSampleLayout) {
  const std::string dir = scratch_dir("calib-cli-camera");
  const RenderCamera cam;
  cv::RNG rng(1);
  std::vector<std::string> args = {"calibrate", "camera", "--board-size", "9x6", "--square-mm", "25", "--out", dir + "/K.yaml", "--json"};
  int i = 0;
  for (const auto& [r, t] : chessboard_poses()) {
    const std::string p = dir + "/view" + std::to_string(i++) + ".png";
    ASSERT_TRUE(cv::imwrite(p, render_chessboard(cam, 9, 6, 25.0, r, t, 1.0, rng)));
    args.push_back(p);
  }
  ASSERT_TRUE(cv::imwrite(dir + "/empty.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(90))));
  args.push_back(dir + "/empty.png");
  const auto res = run_cli(args, 60000);
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const auto j = last_json(res.out);
  EXPECT_EQ(j["views_used"], 12);
  EXPECT_EQ(j["images"], 13);
  ASSERT_EQ(j["no_board"].size(), 1u);
  EXPECT_EQ(j["no_board"][0], dir + "/empty.png");
  EXPECT_NEAR(j["fx"].get<double>(), cam.K(0, 0), 1.5);
  EXPECT_NEAR(j["cy"].get<double>(), cam.K(1, 2), 1.5);
  EXPECT_LT(j["rms_px"].get<double>(), 0.15);

  cv::FileStorage fs(dir + "/K.yaml", cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  EXPECT_NEAR(K.at<double>(0, 0), j["fx"].get<double>(), 1e-6 * K.at<double>(0, 0));  // JSON has 9 digits
  EXPECT_EQ(D.total(), 5u);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
  EXPECT_EQ(static_cast<int>(fs["nframes"]), 12);
}

// OpenCV's left01..left14.jpg (no left10) through the CLI with the flags of the shipped
// left_intrinsics.yml (flags 2: CALIB_FIX_ASPECT_RATIO, aspectRatio 1): the two files agree.
TEST(CalibrateCli, CameraOnOpenCvSampleViewsAgreesWithTheShippedIntrinsics) {
  const char* const left[] = {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg", "left05.jpg", "left06.jpg", "left07.jpg",
                              "left08.jpg", "left09.jpg", "left11.jpg", "left12.jpg", "left13.jpg", "left14.jpg"};
  const std::string samples = EDGEPOSE_OPENCV_SAMPLES_DIR;
  std::string fetch = "sh '" EDGEPOSE_SOURCE_DIR "/tests/data/fetch_opencv_samples.sh' '" + samples + "' left_intrinsics.yml";
  for (const char* f : left) fetch += std::string(" ") + f;
  if (std::system(fetch.c_str()) != 0) GTEST_SKIP() << "*** OpenCV samples unavailable (apt-get download opencv-doc failed) ***";
  const std::string dir = scratch_dir("calib-cli-left");
  std::vector<std::string> args = {"calibrate", "camera", "--board-size", "9x6", "--square-mm", "25",
                                   "--fix-aspect-ratio", "1", "--out", dir + "/K.yaml"};
  for (const char* f : left) args.push_back(samples + "/" + f);
  const auto res = run_cli(args, 60000);
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("calibrated from 13 of 13 images (640x480)"), std::string::npos) << res.out;
  cv::FileStorage ours(dir + "/K.yaml", cv::FileStorage::READ), shipped(samples + "/left_intrinsics.yml", cv::FileStorage::READ);
  ASSERT_TRUE(ours.isOpened() && shipped.isOpened());
  for (const char* key : {"nframes", "image_width", "image_height", "board_width", "board_height", "flags"}) {
    EXPECT_EQ(static_cast<int>(ours[key]), static_cast<int>(shipped[key])) << key;
  }
  cv::Mat K1, K2, D1, D2;
  ours["camera_matrix"] >> K1;
  shipped["camera_matrix"] >> K2;
  ours["distortion_coefficients"] >> D1;
  shipped["distortion_coefficients"] >> D2;
  EXPECT_LT(cv::norm(K1, K2, cv::NORM_INF), 2.0) << K1 << K2;
  EXPECT_LT(cv::norm(D1, D2, cv::NORM_INF), 0.05) << D1 << D2;
  EXPECT_EQ(D1.size(), D2.size());  // 5x1
  EXPECT_NEAR(static_cast<double>(ours["avg_reprojection_error"]), static_cast<double>(shipped["avg_reprojection_error"]), 0.05);
}

TEST(CalibrateCli, CameraErrorsAreOneLineAndExit2) {
  const std::string dir = scratch_dir("calib-cli-camera-bad");
  ASSERT_TRUE(cv::imwrite(dir + "/a.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(90))));
  ASSERT_TRUE(cv::imwrite(dir + "/b.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(200))));
  ASSERT_TRUE(cv::imwrite(dir + "/small.png", cv::Mat(240, 320, CV_8UC1, cv::Scalar(200))));
  write_bytes(dir + "/trunc.png", "\x89PNG\r\n\x1a\n\0\0");
  const std::string out = dir + "/K.yaml";
  struct Bad {
    std::vector<std::string> args;
    const char* expect;
  };
  const Bad cases[] = {
      {{"--board-size", "9x6", "--square-mm", "25", "--out", out, dir + "/a.png", dir + "/b.png"},
       "only 0 of 2 images show the 9x6 board"},
      {{"--board-size", "9", "--square-mm", "25", "--out", out, dir + "/a.png"}, "--board-size '9' is not CxR"},
      {{"--board-size", "9x6mm", "--square-mm", "25", "--out", out, dir + "/a.png"}, "--board-size '9x6mm' is not CxR"},
      {{"--board-size", "9x6", "--out", out, dir + "/a.png"}, "--square-mm S is required"},
      {{"--board-size", "9x6", "--square-mm", "25", dir + "/a.png"}, "--out K.yaml is required"},
      {{"--board-size", "9x6", "--square-mm", "25", "--out", out, dir + "/trunc.png"}, "trunc.png: cannot read"},
      {{"--board-size", "9x6", "--square-mm", "25", "--out", out, dir + "/a.png", dir + "/small.png"}, "small.png: image is 320x240"},
      {{"--board-size", "9x6", "--square-mm", "25", "--out", out, "--bogus"}, "unknown option '--bogus'"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"calibrate", "camera"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto res = run_cli(args);
    EXPECT_EQ(res.exit_code, 2) << c.expect;
    EXPECT_NE(res.err.find(c.expect), std::string::npos) << res.err;
  }
  // The images without a board are named in full on their own line.
  std::vector<std::string> args = {"calibrate", "camera", "--board-size", "9x6", "--square-mm", "25", "--out", out, dir + "/a.png", dir + "/b.png"};
  const auto res = run_cli(args);
  EXPECT_NE(res.err.find("no 9x6 board in: " + dir + "/a.png, " + dir + "/b.png"), std::string::npos) << res.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CalibrateCli, HandEyeRecoversTheCellsTransformInBothModes) {
  for (const auto mode : {calib::HandEyeMode::eye_in_hand, calib::HandEyeMode::eye_to_hand}) {
    const std::string m(calib::to_string(mode));
    const std::string dir = scratch_dir("calib-cli-he-" + m);
    const auto cell = make_cell(mode, 15, 0.2, 0.05, 21);
    write_bytes(dir + "/robot.csv", pose_csv(cell.T_base_gripper));
    write_bytes(dir + "/target.csv", pose_csv(cell.T_cam_target));
    for (const bool robot_world : {false, true}) {
      std::vector<std::string> args = {"calibrate", "hand-eye", "--mode", m, "--robot", dir + "/robot.csv",
                                       "--target", dir + "/target.csv", "--out", dir + "/HE.yaml", "--json"};
      if (robot_world) args.push_back("--robot-world");
      const auto res = run_cli(args);
      ASSERT_EQ(res.exit_code, 0) << res.err;
      const auto j = last_json(res.out);
      EXPECT_EQ(j["T_name"], mode == calib::HandEyeMode::eye_in_hand ? "T_gripper_cam" : "T_base_cam");
      EXPECT_EQ(j["method"], robot_world ? "shah" : "tsai");
      EXPECT_EQ(j["pairs"], 15 * 14 / 2);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) T.matrix()(r, c) = j["T"][r][c].get<double>() * (c == 3 ? 1000.0 : 1.0);  // m -> mm
      }
      EXPECT_LT(angle_between_deg(T, cell.X), 0.2) << m;
      EXPECT_LT(distance_mm(T, cell.X), 5.0) << m;
      EXPECT_LT(j["rms_rotation_deg"].get<double>(), 0.3);
      // HE.yaml carries the same T (metres) for the estimators.
      cv::FileStorage fs(dir + "/HE.yaml", cv::FileStorage::READ);
      cv::Mat Tf;
      fs["T"] >> Tf;
      ASSERT_EQ(Tf.rows, 4);
      EXPECT_NEAR(Tf.at<double>(0, 3), j["T"][0][3].get<double>(), 1e-12);
      EXPECT_EQ(static_cast<std::string>(fs["mode"]), m);
    }
  }
}

TEST(CalibrateCli, HandEyeErrorsNameTheFileLineOrProblem) {
  const std::string dir = scratch_dir("calib-cli-he-bad");
  const auto cell = make_cell(calib::HandEyeMode::eye_in_hand, 6, 0, 0, 3);
  write_bytes(dir + "/robot.csv", pose_csv(cell.T_base_gripper));
  write_bytes(dir + "/target.csv", pose_csv(cell.T_cam_target));
  std::string bad = pose_csv(cell.T_base_gripper);
  bad.insert(bad.find('\n', bad.find('\n', bad.find('\n') + 1) + 1) + 1, "1,2,3,4,5\n");  // becomes line 4
  write_bytes(dir + "/bad.csv", bad);
  write_bytes(dir + "/two.csv", pose_csv({cell.T_base_gripper[0], cell.T_base_gripper[1]}));
  write_bytes(dir + "/two_t.csv", pose_csv({cell.T_cam_target[0], cell.T_cam_target[1]}));
  const std::string r = dir + "/robot.csv", t = dir + "/target.csv", out = dir + "/HE.yaml";
  struct Bad {
    std::vector<std::string> args;
    const char* expect;
  };
  const Bad cases[] = {
      {{"--mode", "eye-in-hand", "--robot", dir + "/bad.csv", "--target", t, "--out", out}, "bad.csv:4: expected 6 columns"},
      {{"--mode", "eye-in-hand", "--robot", dir + "/two.csv", "--target", dir + "/two_t.csv", "--out", out}, "2 poses"},
      {{"--mode", "eye-in-hand", "--robot", r, "--target", dir + "/two_t.csv", "--out", out}, "6 robot poses but 2 target poses"},
      {{"--mode", "eye-in-hand", "--robot", r, "--target", dir + "/none.csv", "--out", out}, "none.csv: cannot open"},
      {{"--mode", "eye-in-hand", "--robot", r, "--target", t}, "--out HE.yaml is required"},
      {{"--robot", r, "--target", t, "--out", out}, "--mode eye-in-hand|eye-to-hand is required"},
      {{"--mode", "eye-on-hand", "--robot", r, "--target", t, "--out", out}, "--mode must be eye-in-hand or eye-to-hand"},
      {{"--mode", "eye-in-hand", "--method", "shah", "--robot", r, "--target", t, "--out", out}, "needs --robot-world"},
      {{"--mode", "eye-in-hand", "--robot-world", "--method", "park", "--robot", r, "--target", t, "--out", out}, "shah or li"},
      {{"--mode", "eye-in-hand", "--rotation", "euler", "--robot", r, "--target", t, "--out", out}, "--rotation 'euler'"},
      {{"--mode", "eye-in-hand", "--robot", r, "--target", t, "--out", out, "--min-rotation-deg", "95"}, "--min-rotation-deg"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"calibrate", "hand-eye"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto res = run_cli(args);
    EXPECT_EQ(res.exit_code, 2) << c.expect << "\n" << res.err;
    EXPECT_NE(res.err.find(c.expect), std::string::npos) << res.err;
    EXPECT_EQ(line_count(res.err), 1) << res.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // Target poses in the wrong convention: accepted, but the residual is pointed out.
  auto res = run_cli({"calibrate", "hand-eye", "--mode", "eye-in-hand", "--robot", r, "--target", t,
                      "--target-rotation", "fixed_xyz", "--out", out});
  EXPECT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.err.find("warning: rotation residual"), std::string::npos) << res.err;
  // Target rows out of order: the motions no longer rotate by the same angles.
  auto shuffled = cell.T_cam_target;
  std::swap(shuffled[0], shuffled[3]);
  std::swap(shuffled[1], shuffled[4]);
  write_bytes(dir + "/shuffled.csv", pose_csv(shuffled));
  res = run_cli({"calibrate", "hand-eye", "--mode", "eye-in-hand", "--robot", r, "--target", dir + "/shuffled.csv", "--out", out});
  EXPECT_NE(res.err.find("rotate by different angles"), std::string::npos) << res.err;
}

}  // namespace
}  // namespace edgepose::test
