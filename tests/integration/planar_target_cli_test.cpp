// SPDX-License-Identifier: Apache-2.0
// edgepose target locate end to end: a rendered view of graf1 at a known pose and a photograph
// without the target, as PNG files through the CLI's --json lines; its one-line usage errors.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_process.hpp"
#include "planar_target_samples.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

// Same camera as the K.yaml below: fx = fy = 900, centre (640, 360), 1280 x 720, no distortion.
const cv::Matx33d kK(900, 0, 640, 0, 900, 360, 0, 0, 1);

constexpr const char* kCameraYaml =
    "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n"
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 900., 0., 640., 0., 900., 360., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n";

class TargetCli : public ::testing::Test {
 protected:
  void SetUp() override {
    samples_ = opencv_samples_dir();
    if (samples_.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
    dir_ = scratch_dir("target-cli");
    write_bytes(dir_ + "/K.yaml", kCameraYaml);
    tmpl_ = samples_ + "/graf1.png";
  }
  std::vector<std::string> base() const {
    return {"target", "locate", "--template", tmpl_, "--target-size-m", "0.8", "0.64", "--camera", dir_ + "/K.yaml"};
  }
  std::string samples_, dir_, tmpl_;
};

TEST_F(TargetCli, JsonPoseOfARenderedViewAndNoPoseWithoutTheTarget) {
  // Target 0.8 x 0.64 m (graf1 is 800 x 640 px), 1.2 m ahead, tilted 25 deg about x, shifted
  // 0.1 m right: image = K [r1 r2 t] S template with S template px -> target m.
  const double a = 25.0 * M_PI / 180.0;
  const cv::Matx33d R(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
  const cv::Vec3d t(0.1, 0.0, 1.2);
  const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  const cv::Matx33d S(0.001, 0, -0.4, 0, 0.001, -0.32, 0, 0, 1);
  const cv::Mat tmpl = cv::imread(tmpl_, cv::IMREAD_GRAYSCALE);
  cv::Mat view(720, 1280, CV_8UC1, cv::Scalar(120));
  cv::warpPerspective(tmpl, view, kK * Rt * S, view.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  ASSERT_TRUE(cv::imwrite(dir_ + "/view.png", view));
  cv::Mat other = cv::imread(samples_ + "/baboon.jpg");
  cv::resize(other, other, cv::Size(1280, 720));
  ASSERT_TRUE(cv::imwrite(dir_ + "/other.png", other));

  auto args = base();
  args.insert(args.end(), {dir_ + "/view.png", dir_ + "/other.png", "--json"});
  const CliResult r = run_cli(args, 60000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(line_count(r.out), 2) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  const auto found = nlohmann::json::parse(line);
  EXPECT_EQ(found["image"], dir_ + "/view.png");
  ASSERT_TRUE(found["found"].get<bool>()) << line;
  ASSERT_EQ(found["T"].size(), 4u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(found["T"][i][3].get<double>(), t[i], 0.01 * cv::norm(t)) << line;  // <= 1 % of range
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(found["T"][i][j].get<double>(), R(i, j), 0.015) << line;
  }
  EXPECT_EQ(found["T"][3][3].get<double>(), 1.0);
  EXPECT_GE(found["inliers"].get<int>(), 20);
  EXPECT_LT(found["reproj_px"].get<double>(), 2.0);
  EXPECT_GT(found["ms"].get<double>(), 0.0);
  EXPECT_TRUE(found["dense"].get<bool>()) << line;  // the photometric refinement ran and was kept
  std::getline(lines, line);
  const auto missing = nlohmann::json::parse(line);
  EXPECT_FALSE(missing["found"].get<bool>()) << line;
  EXPECT_TRUE(missing["T"].is_null()) << line;  // never a pose

  // --no-dense: keypoints only, the pose still within 1 % of range.
  args = base();
  args.insert(args.end(), {dir_ + "/view.png", "--json", "--no-dense"});
  const CliResult k = run_cli(args, 60000);
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const auto keypoints = nlohmann::json::parse(k.out.substr(0, k.out.find('\n')));
  ASSERT_TRUE(keypoints["found"].get<bool>()) << k.out;
  EXPECT_FALSE(keypoints["dense"].get<bool>()) << k.out;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(keypoints["T"][i][3].get<double>(), t[i], 0.01 * cv::norm(t)) << k.out;
}

// --deblur wiener on a view smeared horizontally by 9 px (cv::blur with a 9 x 1 box: the truth):
// the JSON line reports the motion it estimated, that it deconvolved, and the pose.
TEST_F(TargetCli, WienerReportsTheMotionBlur) {
  const cv::Matx33d Rt(1, 0, 0.0, 0, 1, 0.0, 0, 0, 1.5);
  const cv::Matx33d S(0.001, 0, -0.4, 0, 0.001, -0.32, 0, 0, 1);
  const cv::Mat tmpl = cv::imread(tmpl_, cv::IMREAD_GRAYSCALE);
  cv::Mat view(720, 1280, CV_8UC1, cv::Scalar(120));
  cv::warpPerspective(tmpl, view, kK * Rt * S, view.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::blur(view, view, cv::Size(9, 1));
  ASSERT_TRUE(cv::imwrite(dir_ + "/smeared.png", view));
  auto args = base();
  args.insert(args.end(), {dir_ + "/smeared.png", "--deblur", "wiener", "--json"});
  const CliResult r = run_cli(args, 60000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["found"].get<bool>()) << r.out;
  EXPECT_TRUE(j["deblurred"].get<bool>()) << r.out;
  EXPECT_NEAR(j["motion_blur_px"].get<double>(), 9.0, 1.5) << r.out;
  EXPECT_NEAR(j["T"][2][3].get<double>(), 1.5, 0.015) << r.out;  // <= 1 % of range
}

// A real photograph: OpenCV's box.png template in box_in_scene.png (the scene of its
// feature-homography tutorial; no ground-truth pose ships with it). Both detectors must find it,
// fit it to under 2 px RMS, and agree with each other on where it is.
TEST_F(TargetCli, RealPhotographBothDetectorsAgree) {
  write_bytes(dir_ + "/K512.yaml",
              "%YAML:1.0\n---\nimage_width: 512\nimage_height: 384\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
              "   cols: 3\n   dt: d\n   data: [ 500., 0., 256., 0., 500., 192., 0., 0., 1. ]\n");
  std::vector<nlohmann::json> poses;
  for (const char* detector : {"fast-hessian", "orb"}) {
    const CliResult r = run_cli({"target", "locate", "--template", samples_ + "/box.png", "--target-size-m", "0.1", "0.07",
                                 "--camera", dir_ + "/K512.yaml", samples_ + "/box_in_scene.png", "--detector", detector,
                                 "--json"}, 60000);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    poses.push_back(nlohmann::json::parse(r.out));
    ASSERT_TRUE(poses.back()["found"].get<bool>()) << detector << ": " << r.out;
    EXPECT_LT(poses.back()["reproj_px"].get<double>(), 2.0) << detector;
  }
  const cv::Vec3d t0(poses[0]["T"][0][3], poses[0]["T"][1][3], poses[0]["T"][2][3]);
  const cv::Vec3d t1(poses[1]["T"][0][3], poses[1]["T"][1][3], poses[1]["T"][2][3]);
  EXPECT_LT(cv::norm(t0 - t1), 0.05 * cv::norm(t0)) << t0 << " vs " << t1;
}

TEST_F(TargetCli, BadInputsAreOneLineUsageErrors) {
  auto one_line = [](const CliResult& r, const std::string& mention) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
  };
  const std::string img = dir_ + "/ok.png";
  ASSERT_TRUE(cv::imwrite(img, cv::Mat(720, 1280, CV_8UC1, cv::Scalar(50))));
  // Arguments.
  one_line(run_cli({"target", "locate", "--template", tmpl_, img}), "--target-size-m");
  one_line(run_cli({"target", "locate", "--template", tmpl_, "--target-size-m", "0.8", "--camera", dir_ + "/K.yaml", img}),
           "--target-size-m");
  one_line(run_cli({"target", "find"}), "find");
  auto a = base();
  a.insert(a.end(), {"--detector", "sift", img});
  one_line(run_cli(a), "--detector");
  a = base();
  a.insert(a.end(), {"--colour", "hsv", img});
  one_line(run_cli(a), "--colour");
  a = base();
  a.insert(a.end(), {"--deblur", "lucy", img});
  one_line(run_cli(a), "--deblur");
  one_line(run_cli(base()), "IMAGE");
  // A missing intrinsics file.
  one_line(run_cli({"target", "locate", "--template", tmpl_, "--target-size-m", "1", "1", "--camera", dir_ + "/none.yaml", img}),
           "none.yaml");
  // A template with too few features.
  ASSERT_TRUE(cv::imwrite(dir_ + "/flat.png", cv::Mat(300, 300, CV_8UC1, cv::Scalar(128))));
  one_line(run_cli({"target", "locate", "--template", dir_ + "/flat.png", "--target-size-m", "1", "1", "--camera",
                    dir_ + "/K.yaml", img}), "features");
  // Images of the wrong size, of a 16-bit format, and not an image at all.
  ASSERT_TRUE(cv::imwrite(dir_ + "/small.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(50))));
  a = base();
  a.push_back(dir_ + "/small.png");
  one_line(run_cli(a), "640x480");
  ASSERT_TRUE(cv::imwrite(dir_ + "/deep.png", cv::Mat(720, 1280, CV_16UC1, cv::Scalar(50))));
  a = base();
  a.push_back(dir_ + "/deep.png");
  one_line(run_cli(a), "8-bit");
  write_bytes(dir_ + "/junk.png", "not a png");
  a = base();
  a.push_back(dir_ + "/junk.png");
  one_line(run_cli(a), "junk.png");
}

}  // namespace
}  // namespace edgepose::test
