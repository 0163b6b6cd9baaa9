// SPDX-License-Identifier: Apache-2.0
// Chessboard calibration: synthetic views of a known camera (the answer is the rendering model),
// OpenCV's sample views left01..left14.jpg against the intrinsics OpenCV ships with them
// (examples/data/left_intrinsics.yml, an independent result), and too few views refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "calibrate_chessboard_render.hpp"
#include "edgepose/calibrate/chessboard_calibration.hpp"

namespace {

namespace calib = edgepose::calib;
using edgepose::core::Errc;

// OpenCV's left*.jpg (left10 is not in the set) and its intrinsics, fetched once into the build tree.
const char* const kLeft[] = {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg", "left05.jpg",
                             "left06.jpg", "left07.jpg", "left08.jpg", "left09.jpg", "left11.jpg",
                             "left12.jpg", "left13.jpg", "left14.jpg"};

std::string samples_dir() {
  static const std::string dir = [] {
    const std::string d = EDGEPOSE_OPENCV_SAMPLES_DIR;
    std::string cmd = "sh '" EDGEPOSE_SOURCE_DIR "/tests/data/fetch_opencv_samples.sh' '" + d + "' left_intrinsics.yml";
    for (const char* f : kLeft) cmd += std::string(" ") + f;
    return std::system(cmd.c_str()) == 0 ? d : std::string();
  }();
  return dir;
}

std::vector<calib::ChessboardView> detect(const std::vector<std::string>& paths, const calib::ChessboardSpec& board,
                                          cv::Size& size) {
  std::vector<calib::ChessboardView> views;
  for (const auto& p : paths) {
    const cv::Mat grey = cv::imread(p, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(grey.empty()) << p;
    size = grey.size();
    calib::ChessboardView v;
    v.name = p;
    v.found = calib::find_chessboard(grey, board, v.corners);
    views.push_back(v);
  }
  return views;
}

TEST(CalibrateCamera, RecoversTheRenderingCameraFromSyntheticViews) {
  const edgepose::test::RenderCamera cam;
  cv::RNG rng(7);
  calib::CameraCalibrationConfig config;
  config.board = {9, 6, 25.0};
  std::vector<calib::ChessboardView> views;
  for (const auto& [r, t] : edgepose::test::chessboard_poses()) {
    const cv::Mat img = edgepose::test::render_chessboard(cam, 9, 6, 25.0, r, t, 2.0, rng);
    calib::ChessboardView v;
    v.name = "view" + std::to_string(views.size());
    v.found = calib::find_chessboard(img, config.board, v.corners);
    EXPECT_TRUE(v.found) << v.name;
    views.push_back(v);
  }
  auto c = calib::calibrate_camera(views, cam.size, config);
  ASSERT_TRUE(c) << c.error().message();
  const auto& K = c->camera.K;
  const auto& d = c->camera.distortion;
  std::printf("synthetic: fx %.3f fy %.3f cx %.3f cy %.3f k1 %.4f k2 %.4f p1 %.5f p2 %.5f k3 %.4f rms %.3f px; "
              "sigma fx fy cx cy %.2f %.2f %.2f %.2f\n",
              K(0, 0), K(1, 1), K(0, 2), K(1, 2), d[0], d[1], d[2], d[3], d[4], c->rms_px, c->std_dev_fx_fy_cx_cy(0),
              c->std_dev_fx_fy_cx_cy(1), c->std_dev_fx_fy_cx_cy(2), c->std_dev_fx_fy_cx_cy(3));
  EXPECT_EQ(c->views.size(), 12u);
  EXPECT_LT(c->rms_px, 0.15);  // 2 grey levels of noise on anti-aliased edges
  EXPECT_NEAR(K(0, 0), cam.K(0, 0), 1.5);
  EXPECT_NEAR(K(1, 1), cam.K(1, 1), 1.5);
  // The principal point is the least constrained (1-sigma ~0.5 px here): 2 px.
  EXPECT_NEAR(K(0, 2), cam.K(0, 2), 2.0);
  EXPECT_NEAR(K(1, 2), cam.K(1, 2), 2.0);
  EXPECT_NEAR(d[0], cam.dist[0], 0.02);
  EXPECT_NEAR(d[1], cam.dist[1], 0.08);
  EXPECT_NEAR(d[2], cam.dist[2], 0.001);
  EXPECT_NEAR(d[3], cam.dist[3], 0.001);
  // The recovered extrinsics too: view 0 is 380 mm away.
  EXPECT_NEAR(c->views[0].t_cam_board_mm(2), edgepose::test::chessboard_poses()[0].second[2], 2.0);
}

TEST(CalibrateCamera, OpenCvSampleViewsMatchTheShippedIntrinsics) {
  const std::string dir = samples_dir();
  if (dir.empty()) GTEST_SKIP() << "OpenCV sample images unavailable (apt-get download opencv-doc failed)";
  std::vector<std::string> paths;
  for (const char* f : kLeft) paths.push_back(dir + "/" + f);
  calib::CameraCalibrationConfig config;
  config.board = {9, 6, 25.0};
  // left_intrinsics.yml was made with flags 2 (CALIB_FIX_ASPECT_RATIO, aspectRatio 1): the same here.
  config.fix_aspect_ratio = true;
  config.aspect_ratio = 1.0;
  cv::Size size;
  const auto views = detect(paths, config.board, size);
  for (const auto& v : views) EXPECT_TRUE(v.found) << v.name;
  auto c = calib::calibrate_camera(views, size, config);
  ASSERT_TRUE(c) << c.error().message();
  auto shipped = calib::read_camera_intrinsics((dir + "/left_intrinsics.yml").c_str());
  ASSERT_TRUE(shipped) << shipped.error().message();
  const auto& K = c->camera.K;
  const auto& S = shipped->K;
  std::printf("left01..14: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px (shipped fx %.3f cx %.3f cy %.3f rms 0.3926)\n",
              K(0, 0), K(1, 1), K(0, 2), K(1, 2), c->rms_px, S(0, 0), S(0, 2), S(1, 2));
  EXPECT_EQ(size, cv::Size(shipped->width, shipped->height));
  EXPECT_EQ(c->views.size(), 13u);
  EXPECT_DOUBLE_EQ(K(0, 0), K(1, 1));  // the aspect ratio was held
  EXPECT_NEAR(K(0, 0), S(0, 0), 2.0);
  EXPECT_NEAR(K(0, 2), S(0, 2), 2.0);
  EXPECT_NEAR(K(1, 2), S(1, 2), 2.0);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(c->camera.distortion[i], shipped->distortion[i], 0.05) << "coefficient " << i;
  EXPECT_LT(c->rms_px, 0.5);
  EXPECT_NEAR(c->rms_px, 0.3926, 0.05);  // avg_reprojection_error in left_intrinsics.yml
}

TEST(CalibrateCamera, OpenCvSampleViewsAreSelfConsistentWithFreeAspectRatio) {
  const std::string dir = samples_dir();
  if (dir.empty()) GTEST_SKIP() << "OpenCV sample images unavailable";
  calib::CameraCalibrationConfig config;
  config.board = {9, 6, 25.0};
  std::vector<std::string> all, odd, even;
  for (std::size_t i = 0; i < std::size(kLeft); ++i) {
    all.push_back(dir + "/" + kLeft[i]);
    (i % 2 ? odd : even).push_back(all.back());
  }
  cv::Size size;
  auto full = calib::calibrate_camera(detect(all, config.board, size), size, config);
  auto a = calib::calibrate_camera(detect(odd, config.board, size), size, config);
  auto b = calib::calibrate_camera(detect(even, config.board, size), size, config);
  ASSERT_TRUE(full && a && b);
  const auto& K = full->camera.K;
  std::printf("free aspect: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f; halves fx %.2f / %.2f cx %.2f / %.2f\n", K(0, 0),
              K(1, 1), K(0, 2), K(1, 2), full->rms_px, a->camera.K(0, 0), b->camera.K(0, 0), a->camera.K(0, 2),
              b->camera.K(0, 2));
  EXPECT_LT(full->rms_px, 0.5);
  EXPECT_NEAR(K(0, 0) / K(1, 1), 1.0, 0.01);          // square pixels
  EXPECT_NEAR(K(0, 2), size.width / 2.0, 0.1 * size.width);   // principal point near the centre
  EXPECT_NEAR(K(1, 2), size.height / 2.0, 0.1 * size.height);
  for (const auto* half : {&a->camera, &b->camera}) {  // each half (6 or 7 views) agrees with the whole
    EXPECT_NEAR(half->K(0, 0), K(0, 0), 0.02 * K(0, 0));
    EXPECT_NEAR(half->K(0, 2), K(0, 2), 10.0);
    EXPECT_NEAR(half->K(1, 2), K(1, 2), 10.0);
  }
}

TEST(CalibrateCamera, TooFewViewsAreRefusedNamingTheImagesWithoutABoard) {
  const edgepose::test::RenderCamera cam;
  cv::RNG rng(3);
  calib::CameraCalibrationConfig config;
  config.board = {9, 6, 25.0};
  std::vector<calib::ChessboardView> views;
  const auto poses = edgepose::test::chessboard_poses();
  for (int i = 0; i < 4; ++i) {
    calib::ChessboardView v;
    v.name = "board" + std::to_string(i) + ".png";
    v.found = calib::find_chessboard(edgepose::test::render_chessboard(cam, 9, 6, 25.0, poses[i].first, poses[i].second, 1.0, rng),
                                     config.board, v.corners);
    ASSERT_TRUE(v.found);
    views.push_back(v);
  }
  calib::ChessboardView blank;
  blank.name = "blank.png";
  blank.found = calib::find_chessboard(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), config.board, blank.corners);
  EXPECT_FALSE(blank.found);
  views.push_back(blank);
  // A 9x6 board is not found as a 7x6 one? It is (a sub-board); a 10x6 one must not be.
  std::vector<cv::Point2f> corners;
  EXPECT_FALSE(calib::find_chessboard(edgepose::test::render_chessboard(cam, 9, 6, 25.0, poses[0].first, poses[0].second, 1.0, rng),
                                      {10, 6, 25.0}, corners));

  auto c = calib::calibrate_camera(views, cam.size, config);  // 4 usable < 5
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, Errc::corrupt_data);
  const std::string msg(c.error().message());
  EXPECT_NE(msg.find("only 4 of 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("blank.png"), std::string::npos) << msg;
  config.min_views = 4;
  EXPECT_TRUE(calib::calibrate_camera(views, cam.size, config));

  config.board.square_mm = 0;
  auto bad = calib::calibrate_camera(views, cam.size, config);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, Errc::invalid_argument);
}

}  // namespace
