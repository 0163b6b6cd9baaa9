// SPDX-License-Identifier: Apache-2.0
// `edgepose run` on a real GigE Vision stream: arv-fake-gv-camera-0.8 on loopback inside this
// binary's private network namespace (the CLI child inherits it) -> the aravis source ->
// planar-target -> the pose-file CSV. The simulator can only show its own test pattern (its -g
// option takes a GenICam description, not an image), so every frame is `no_target`; the test is
// about the stream: frames reach the sink, killing the simulator gives `lost` (never a stale
// pose), and a restarted simulator is reconnected to and frames flow again.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "aravis_sim.hpp"
#include "cli_process.hpp"
#include "planar_target_samples.hpp"
#include "runner_camera_scene.hpp"

namespace edgepose::test {
namespace {

using namespace camera;
using std::chrono::milliseconds;

std::string camera_board(const std::string& dir, const std::string& template_path) {
  write_intrinsics(dir + "/K.yaml");
  return std::string("board: fake-camera\narch: x86_64\n"
                     "sources:\n  cam:\n    backend: aravis\n    address: ") + aravis::kCameraAddress + "\n"
         "    camera:\n      pixel_format: mono8\n      roi: {x: 0, y: 0, width: 640, height: 480}\n"
         "      frame_rate_hz: 20\n      buffers: 4\n      reconnect_backoff_min_ms: 100\n      reconnect_backoff_max_ms: 400\n" +
         planar_target_yaml(template_path, "K.yaml") +
         "outputs:\n  - kind: pose-file\n    path: poses.csv\n"
         "runner: {status_period_ms: 500, acquire_timeout_ms: 300, watchdog_ms: 3000}\n";
}

// The row index ranges of each run of equal statuses, in order.
std::vector<std::pair<std::string, int>> runs_of(const std::vector<CsvPose>& rows) {
  std::vector<std::pair<std::string, int>> runs;
  for (const CsvPose& p : rows) {
    if (runs.empty() || runs.back().first != p.status) runs.emplace_back(p.status, 0);
    ++runs.back().second;
  }
  return runs;
}

TEST(RunnerFakeCamera, FramesReachTheSinkKillingTheCameraGivesLostAndARestartRecovers) {
  const std::string samples = opencv_samples_dir();
  if (samples.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
  const std::string dir = scratch_dir("runner-fake-camera");
  write_bytes(dir + "/board.yaml", camera_board(dir, samples + "/graf1.png"));
  aravis::FakeCamera camera;
  ASSERT_TRUE(camera.start()) << "arv-fake-gv-camera-0.8 did not come up";

  std::atomic<bool> stop{false};
  CliResult r;
  std::thread cli([&] { r = run_cli_until({"run", "--board", dir + "/board.yaml", "--json"}, stop, 60000, dir); });
  std::this_thread::sleep_for(milliseconds(2500));  // streaming
  camera.kill_hard();                               // the cable is pulled
  std::this_thread::sleep_for(milliseconds(2000));
  const bool restarted = camera.start();
  std::this_thread::sleep_for(milliseconds(3000));  // reconnect (backoff <= 400 ms) and stream again
  stop.store(true);
  cli.join();
  ASSERT_TRUE(restarted);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::vector<CsvPose> rows = read_pose_csv(dir + "/poses.csv");
  const auto runs = runs_of(rows);
  std::string shape;
  for (const auto& [status, n] : runs) shape += status + " x" + std::to_string(n) + ", ";
  SCOPED_TRACE("status runs: " + shape);
  // no_target (streaming) -> lost (camera gone) -> no_target (reconnected) -> lost (the end).
  // A frame may arrive incomplete around the kill (skipped, counted corrupt), never as a pose.
  ASSERT_GE(runs.size(), 4u);
  EXPECT_EQ(runs[0].first, "no_target");
  EXPECT_GE(runs[0].second, 10) << "about 20 fps for 2.5 s";
  EXPECT_EQ(runs[1].first, "lost");
  EXPECT_GE(runs[1].second, 3) << "one lost per 300 ms acquire deadline while the camera is away";
  EXPECT_EQ(runs[2].first, "no_target");
  EXPECT_GE(runs[2].second, 10) << "frames again after the reconnect";
  EXPECT_EQ(runs.back().first, "lost");
  for (const CsvPose& p : rows) {
    EXPECT_NE(p.status, "ok") << "the test pattern has no target: a pose would be made up";
    EXPECT_NE(p.status, "fault");
    EXPECT_TRUE(p.T.isApprox(Eigen::Isometry3d::Identity()));
  }
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GT(rows[i].sequence, rows[i - 1].sequence);
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_EQ(summary["end"], "signal");
  EXPECT_EQ(summary["estimator_errors"], 0);
  std::printf("fake camera through the runner: %s | %s\n", shape.c_str(), summary.dump().c_str());
}

// The camera's ROI must match the intrinsics: a 320 x 240 ROI with a 640 x 480 K.yaml is a
// one-line configure error naming both sizes, before any frame.
TEST(RunnerFakeCamera, AnRoiOtherThanTheIntrinsicsIsAOneLineConfigureError) {
  const std::string samples = opencv_samples_dir();
  if (samples.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable ***";
  const std::string dir = scratch_dir("runner-fake-camera-roi");
  std::string yaml = camera_board(dir, samples + "/graf1.png");
  yaml.replace(yaml.find("width: 640, height: 480"), 23, "width: 320, height: 240");
  write_bytes(dir + "/board.yaml", yaml);
  aravis::FakeCamera camera;
  ASSERT_TRUE(camera.start());
  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml"}, 30000, -1, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("640x480"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace edgepose::test
