// SPDX-License-Identifier: Apache-2.0
// Board files with a camera pipeline: the `camera:` settings of an aravis source, the
// planar-target estimator section, the estimator/source role check, and one-line errors.
#include <gtest/gtest.h>

#include "backend_registry.hpp"
#include "board_file.hpp"
#include "test_files.hpp"

namespace edgepose::tools {
namespace {

using core::Errc;

constexpr const char* kCamera =
    "board: c\narch: x86_64\nsources:\n  cam:\n    backend: aravis\n    address: 192.168.3.20\n"
    "    camera:\n      pixel_format: bgr8\n      exposure_us: 2500\n      gain: 6\n"
    "      roi: {x: 16, y: 8, width: 1920, height: 1080}\n      trigger: software\n"
    "      packet_size_bytes: 8192\n      buffers: 6\n      reconnect_backoff_max_ms: 5000\n"
    "estimator:\n  kind: planar-target\n  input: cam\n  planar_target:\n    template: data/target.png\n"
    "    target_size_m: [0.5, 0.25]\n    intrinsics: data/K.yaml\n    detector: orb\n    deblur: rl\n    tracking: false\n"
    "outputs:\n  - kind: pose-file\n    path: p.csv\n";

core::Result<Board> load_text(const std::string& name, const std::string& yaml) {
  const std::string path = test::scratch_dir("board-camera-" + name) + "/board.yaml";
  test::write_bytes(path, yaml);
  return load_board(path);
}

TEST(BoardCamera, ReadsEveryCameraAndEstimatorField) {
  auto b = load_text("good", kCamera);
  ASSERT_TRUE(b) << b.error().message();
  const CameraSpec& c = b->sources.at(0).camera;
  EXPECT_TRUE(c.present);
  EXPECT_EQ(c.pixel_format, "bgr8");
  EXPECT_EQ(c.exposure_us, 2500);
  EXPECT_EQ(c.gain, 6);
  EXPECT_EQ(c.roi_x, 16u);
  EXPECT_EQ(c.roi_y, 8u);
  EXPECT_EQ(c.roi_width, 1920u);
  EXPECT_EQ(c.roi_height, 1080u);
  EXPECT_EQ(c.trigger, "software");
  EXPECT_EQ(c.packet_size_bytes, 8192u);
  EXPECT_EQ(c.buffers, 6u);
  EXPECT_EQ(c.reconnect_backoff_min_ms, 100) << "default";
  EXPECT_EQ(c.reconnect_backoff_max_ms, 5000);
  const PlanarTargetSpec& p = b->estimator.planar_target;
  EXPECT_NE(p.template_path.find("board-camera-good/data/target.png"), std::string::npos) << "resolved against the board file";
  EXPECT_NE(p.intrinsics.find("board-camera-good/data/K.yaml"), std::string::npos);
  EXPECT_EQ(p.width_m, 0.5);
  EXPECT_EQ(p.height_m, 0.25);
  EXPECT_EQ(p.detector, "orb");
  EXPECT_EQ(p.deblur, "rl");
  EXPECT_FALSE(p.tracking);
  EXPECT_EQ(p.min_inliers, 20) << "default";
}

TEST(BoardCamera, DefaultsKeepTheCamerasOwnSettings) {
  std::string yaml = kCamera;
  const std::size_t from = yaml.find("    camera:\n");
  yaml.erase(from, yaml.find("estimator:") - from);
  auto b = load_text("defaults", yaml);
  ASSERT_TRUE(b) << b.error().message();
  const CameraSpec& c = b->sources.at(0).camera;
  EXPECT_FALSE(c.present);
  EXPECT_EQ(c.pixel_format, "mono8");
  EXPECT_EQ(c.exposure_us, 0) << "0: keep";
  EXPECT_LT(c.gain, 0) << "< 0: keep";
  EXPECT_EQ(c.trigger, "free_run");
  EXPECT_EQ(c.buffers, 0u) << "0: capacities.buffers";
}

TEST(BoardCamera, TheShippedCameraBoardIsValid) {
  auto b = load_board(std::string(EDGEPOSE_SOURCE_DIR) + "/boards/host-sim-camera/board.yaml");
  ASSERT_TRUE(b) << b.error().message();
  EXPECT_EQ(b->estimator.kind, "planar-target");
  EXPECT_EQ(b->sources.at(0).backend, "replay-images");
}

TEST(BoardCamera, RegistryKnowsTheEstimatorsAndWhatTheyRead) {
  ASSERT_NE(find_estimator("planar-target"), nullptr);
  EXPECT_EQ(find_estimator("planar-target")->input, BackendRole::frame);
  EXPECT_EQ(find_estimator("scan-centroid")->input, BackendRole::scan);
  ASSERT_NE(find_estimator("binpick-pnp"), nullptr) << "named for the bin-picking helper";
#if EDGEPOSE_RUNNER_BINPICK_PNP  // edgepose_est_bin_picking_pnp was built (tools/edgepose/CMakeLists.txt)
  EXPECT_TRUE(find_estimator("binpick-pnp")->built);
#else
  EXPECT_FALSE(find_estimator("binpick-pnp")->built);
#endif
  EXPECT_EQ(find_estimator("sift"), nullptr);
#if EDGEPOSE_HAVE_ARAVIS
  EXPECT_TRUE(find_backend("aravis")->built);
#else
  EXPECT_FALSE(find_backend("aravis")->built);
#endif
}

struct BadCamera {
  const char* name;
  const char* from;
  const char* to;
  const char* must_mention;
};

class BoardCameraErrors : public ::testing::TestWithParam<BadCamera> {};

TEST_P(BoardCameraErrors, OneLineNamingTheField) {
  std::string yaml = kCamera;
  const std::string from = GetParam().from;
  ASSERT_NE(yaml.find(from), std::string::npos) << from;
  yaml.replace(yaml.find(from), from.size(), GetParam().to);
  auto b = load_text(GetParam().name, yaml);
  ASSERT_FALSE(b) << "accepted:\n" << yaml;
  EXPECT_EQ(b.error().code, Errc::invalid_config);
  const std::string_view msg = b.error().message();
  EXPECT_EQ(msg.find('\n'), std::string_view::npos) << "one line";
  EXPECT_NE(msg.find(GetParam().must_mention), std::string_view::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Mistakes, BoardCameraErrors,
    ::testing::Values(
        BadCamera{"pixel_format", "pixel_format: bgr8", "pixel_format: yuv422",
                  "sources.cam.camera.pixel_format: expected one of bayer_gb8|bayer_rg8|bgr8|mono16|mono8|rgb8, got 'yuv422'"},
        BadCamera{"format_for_estimator", "pixel_format: bgr8", "pixel_format: bayer_rg8",
                  "sources.cam.camera.pixel_format: planar-target reads mono8, rgb8 or bgr8, got bayer_rg8"},
        BadCamera{"trigger", "trigger: software", "trigger: line2", "sources.cam.camera.trigger"},
        BadCamera{"rate_with_trigger", "trigger: software", "trigger: software\n      frame_rate_hz: 30",
                  "camera.frame_rate_hz: applies to trigger free_run only"},
        BadCamera{"roi_field", "roi: {x: 16,", "roi: {left: 16,", "sources.cam.camera.roi.left: unknown field"},
        BadCamera{"pool", "buffers: 6", "buffers: 1", "sources.cam.camera.buffers: expected a whole number in [2, 64]"},
        BadCamera{"backoff", "reconnect_backoff_max_ms: 5000", "reconnect_backoff_max_ms: 50",
                  "reconnect_backoff_max_ms: must be >= reconnect_backoff_min_ms"},
        BadCamera{"camera_unknown", "gain: 6", "gain: 6\n      gamma: 1", "sources.cam.camera.gamma: unknown field"},
        BadCamera{"camera_on_replay", "backend: aravis\n    address: 192.168.3.20",
                  "backend: replay-images\n    path: views", "sources.cam.camera: camera settings apply to camera backends"},
        BadCamera{"no_address", "    address: 192.168.3.20\n", "", "sources.cam.address: missing (aravis needs"},
        BadCamera{"no_planar_section", "  planar_target:\n", "  planar_targets:\n", "estimator.planar_target: missing"},
        BadCamera{"size_one_value", "target_size_m: [0.5, 0.25]", "target_size_m: 0.5",
                  "estimator.planar_target.target_size_m: expected [width, height] in metres"},
        BadCamera{"size_negative", "target_size_m: [0.5, 0.25]", "target_size_m: [0.5, -1]",
                  "estimator.planar_target.target_size_m"},
        BadCamera{"no_template", "    template: data/target.png\n", "", "estimator.planar_target.template: missing"},
        BadCamera{"detector", "detector: orb", "detector: sift", "estimator.planar_target.detector"},
        BadCamera{"unknown_estimator", "kind: planar-target", "kind: aruco", "estimator.kind: unknown estimator 'aruco'"},
        BadCamera{"section_for_other_kind", "kind: planar-target", "kind: binpick-pnp",
                  "estimator.planar_target: applies to kind planar-target only"},
        BadCamera{"scan_estimator_on_camera", "kind: planar-target\n  input: cam\n  planar_target:\n    template: data/target.png\n"
                  "    target_size_m: [0.5, 0.25]\n    intrinsics: data/K.yaml\n    detector: orb\n    deblur: rl\n    tracking: false\n",
                  "kind: scan-centroid\n  input: cam\n",
                  "estimator.input: scan-centroid reads scans, got source 'cam' (aravis) which gives images"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace edgepose::tools
