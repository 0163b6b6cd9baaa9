// SPDX-License-Identifier: Apache-2.0
// K.yaml: what the writer produces is what OpenCV's sample writes (checked with cv::FileStorage
// directly, not our reader), the reader round-trips it, and each broken file gets its own error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "edgepose/calibrate/camera_intrinsics.hpp"

namespace {

namespace calib = edgepose::calib;
using edgepose::core::Errc;

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("edgepose_calib_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = scratch(name);
  std::ofstream(p) << text;
  return p;
}

calib::CameraCalibration sample_calibration() {
  calib::CameraCalibration c;
  c.camera.K << 1000.5, 0, 959.25, 0, 1001.25, 540.75, 0, 0, 1;
  c.camera.distortion = {-0.1, 0.02, 0.001, -0.002, 0.0005};
  c.camera.width = 1920;
  c.camera.height = 1080;
  c.rms_px = 0.25;
  c.board_cols = 9;
  c.board_rows = 6;
  c.square_mm = 25;
  c.views = {{"a.png", 0.2, {0.1, 0.2, 0.3}, {10, 20, 500}}, {"b.png", 0.3, {-0.1, 0, 0.2}, {-5, 0, 450}}};
  return c;
}

TEST(CalibrateIntrinsicsFile, WritesTheKeysOfOpenCvsCalibrationSample) {
  const std::string path = scratch("K.yaml");
  ASSERT_TRUE(calib::write_camera_calibration(path.c_str(), sample_calibration()));
  // Read back with FileStorage itself: the keys and shapes of samples/cpp/calibration.cpp.
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K, d, per_view, extr;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> d;
  fs["per_view_reprojection_errors"] >> per_view;
  fs["extrinsic_parameters"] >> extr;
  EXPECT_EQ(static_cast<int>(fs["nframes"]), 2);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 1920);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 1080);
  EXPECT_EQ(static_cast<int>(fs["board_width"]), 9);
  EXPECT_EQ(static_cast<int>(fs["board_height"]), 6);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["avg_reprojection_error"]), 0.25);
  EXPECT_DOUBLE_EQ(K.at<double>(0, 0), 1000.5);
  EXPECT_DOUBLE_EQ(K.at<double>(1, 2), 540.75);
  EXPECT_EQ(d.rows, 5);
  EXPECT_EQ(d.cols, 1);
  EXPECT_DOUBLE_EQ(d.at<double>(4), 0.0005);
  EXPECT_EQ(per_view.total(), 2u);
  EXPECT_EQ(extr.rows, 2);
  EXPECT_EQ(extr.cols, 6);
  EXPECT_DOUBLE_EQ(extr.at<double>(1, 5), 450.0);
  EXPECT_EQ(static_cast<std::string>(fs["view_names"][1]), "b.png");
}

TEST(CalibrateIntrinsicsFile, ReaderRoundTripsTheWriter) {
  const std::string path = scratch("K_round.yaml");
  const auto c = sample_calibration();
  ASSERT_TRUE(calib::write_camera_calibration(path.c_str(), c));
  auto r = calib::read_camera_intrinsics(path.c_str());
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r->K, c.camera.K);  // FileStorage writes doubles with 17 digits: exact
  EXPECT_EQ(r->distortion, c.camera.distortion);
  EXPECT_EQ(r->width, 1920);
  EXPECT_EQ(r->height, 1080);
}

TEST(CalibrateIntrinsicsFile, ReadsAHandWrittenFileWithARowVectorAndFourCoefficients) {
  const std::string p = write_text("hand.yaml",
                                   "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                   "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                   "   data: [ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]\n"
                                   "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: f\n"
                                   "   data: [ 0.5, -0.25, 0., 0. ]\n");
  auto r = calib::read_camera_intrinsics(p.c_str());
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r->K(1, 1), 510.0);
  ASSERT_EQ(r->distortion.size(), 4u);
  EXPECT_EQ(r->distortion[1], -0.25);
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expect;  ///< a fragment of the message
};

TEST(CalibrateIntrinsicsFile, EachBrokenFileGetsAClearError) {
  const std::string K3 = "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n";
  const std::string D5 = "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
                         "   data: [ 0., 0., 0., 0., 0. ]\n";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  const std::string head = "%YAML:1.0\n---\n";
  const BadCase cases[] = {
      {"no_k.yaml", head + D5 + size, "camera_matrix missing"},
      {"no_d.yaml", head + K3 + size, "distortion_coefficients missing"},
      {"no_w.yaml", head + K3 + D5 + "image_height: 480\n", "image_width missing"},
      {"k23.yaml",
       head + "camera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0. ]\n" + D5 + size,
       "camera_matrix is 2x3, expected 3x3"},
      {"d3.yaml", head + K3 + "distortion_coefficients: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 0. ]\n" + size,
       "distortion_coefficients is 3x1"},
      {"d33.yaml",
       head + K3 + "distortion_coefficients: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 0., 0., 0., 0., 0., 0., 0., 0., 0. ]\n" + size,
       "distortion_coefficients is 3x3"},
      {"fneg.yaml",
       head + "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ -5., 0., 320., 0., 500., 240., 0., 0., 1. ]\n" + D5 + size,
       "focal lengths must be > 0"},
      {"w0.yaml", head + K3 + D5 + "image_width: 0\nimage_height: 480\n", "must be > 0"},
      {"text.yaml", "this is not yaml: [\n", ""},
  };
  for (const auto& c : cases) {
    const std::string p = write_text(c.name, c.text);
    auto r = calib::read_camera_intrinsics(p.c_str());
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().code, Errc::corrupt_data) << c.name;
    const std::string msg(r.error().message());
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.name), std::string::npos) << "the message names the file: " << msg;
  }
  auto missing = calib::read_camera_intrinsics(scratch("does_not_exist.yaml").c_str());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::not_found);
}

}  // namespace
