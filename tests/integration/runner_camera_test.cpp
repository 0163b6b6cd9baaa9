// SPDX-License-Identifier: Apache-2.0
// `edgepose run` with a camera pipeline: a folder of views of a real textured image (graf1)
// rendered at known poses -> replay-images -> planar-target -> the pose-file CSV and a Modbus
// TCP cell read by mbpoll. The expected poses are the ones the views were rendered at.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_process.hpp"
#include "modbus_test_peer.hpp"
#include "planar_target_samples.hpp"
#include "runner_camera_scene.hpp"

namespace edgepose::test {
namespace {

using namespace camera;

class RunnerCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string samples = opencv_samples_dir();
    if (samples.empty()) GTEST_SKIP() << "*** OpenCV samples unavailable: fetch_opencv_samples.sh could not get opencv-doc ***";
    template_ = samples + "/graf1.png";
    baboon_ = samples + "/baboon.jpg";
    tmpl_ = cv::imread(template_, cv::IMREAD_GRAYSCALE);
    ASSERT_EQ(tmpl_.cols, 800);
  }
  std::string board(const std::string& dir, const std::string& source_extra, const std::string& outputs, bool tracking = true) const {
    write_intrinsics(dir + "/K.yaml");
    return "board: cam-test\narch: x86_64\ncapacities: {buffers: 2, max_image_width: 640, max_image_height: 480}\n"
           "sources:\n  cam:\n    backend: replay-images\n    path: views\n" + source_extra +
           planar_target_yaml(template_, "K.yaml", tracking) + "outputs:\n  - kind: pose-file\n    path: poses.csv\n" + outputs +
           "runner: {status_period_ms: 200, acquire_timeout_ms: 500}\n";
  }
  std::string template_, baboon_;
  cv::Mat tmpl_;
};

// Hand-chosen poses: frontal, tilted about x, about y, and about all three axes, 1.2-1.6 m away.
const std::vector<Eigen::Isometry3d> kPoses = {
    pose(0, 0, 0, 0.0, 0.0, 1.5), pose(25, 0, 0, 0.1, 0.0, 1.2), pose(0, -30, 0, -0.1, 0.05, 1.6),
    pose(-20, 10, 20, 0.0, -0.05, 1.4)};

TEST_F(RunnerCamera, RenderedViewsGiveTheirPosesAndAViewWithoutTheTargetGivesNone) {
  const std::string dir = scratch_dir("runner-camera-views");
  std::filesystem::create_directories(dir + "/views");
  for (std::size_t i = 0; i < kPoses.size(); ++i) {
    ASSERT_TRUE(cv::imwrite(dir + "/views/view" + std::to_string(i) + ".png", render(tmpl_, kPoses[i])));
  }
  cv::Mat other = cv::imread(baboon_, cv::IMREAD_GRAYSCALE);  // a photograph without the target
  cv::resize(other, other, cv::Size(kWidth, kHeight));
  ASSERT_TRUE(cv::imwrite(dir + "/views/view9.png", other));
  // Unrelated stills with tracking on: each view is first searched around the previous one's
  // pose, and a tracked search whose pose fails must search the whole image again (view 1
  // after view 0 came out no_target before it did).
  write_bytes(dir + "/board.yaml", board(dir, "", "", true));

  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml", "--json"}, 60000, -1, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_EQ(summary["frames"], 5) << r.out;
  EXPECT_EQ(summary["end"], "end of data");
  EXPECT_EQ(summary["estimator_errors"], 0);

  const std::vector<CsvPose> rows = read_pose_csv(dir + "/poses.csv");
  ASSERT_EQ(rows.size(), 6u) << "5 images and the final lost";
  for (std::size_t i = 0; i < kPoses.size(); ++i) {
    SCOPED_TRACE("view " + std::to_string(i));
    EXPECT_EQ(rows[i].status, "ok");
    EXPECT_EQ(rows[i].parent, "cam");
    EXPECT_EQ(rows[i].child, "target");
    EXPECT_EQ(rows[i].sequence, i);
    const double distance = kPoses[i].translation().norm();
    EXPECT_LT((rows[i].T.translation() - kPoses[i].translation()).norm(), 0.01 * distance)  // issue 6: <= 1 % of range
        << rows[i].T.translation().transpose() << " vs " << kPoses[i].translation().transpose();
    EXPECT_LT(rotation_error_deg(rows[i].T, kPoses[i]), 1.0);  // issue 6: <= 1 deg
  }
  EXPECT_EQ(rows[4].status, "no_target");  // never a pose without the target
  EXPECT_TRUE(rows[4].T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(rows[5].status, "lost");  // the stream ended
}

// The same pipeline serving a Modbus TCP cell: mbpoll (a real peer) reads the register map
// (docs/register-map.md: x y z in mm, then qw qx qy qz, float32 abcd from register 39) while one
// view loops; the values are the view's rendered pose.
TEST_F(RunnerCamera, AModbusCellServesThePoseOfTheView) {
  const std::string dir = scratch_dir("runner-camera-modbus");
  std::filesystem::create_directories(dir + "/views");
  const Eigen::Isometry3d truth = kPoses[1];
  ASSERT_TRUE(cv::imwrite(dir + "/views/view.png", render(tmpl_, truth)));
  const std::uint16_t port = modbus::free_tcp_port();
  write_bytes(dir + "/board.yaml",
              board(dir, "    rate_hz: 20\n    loop: true\n",
                    "  - kind: modbus-tcp\n    address: 127.0.0.1\n    port: " + std::to_string(port) + "\n"));
  std::atomic<bool> stop{false};
  CliResult r;
  std::thread cli([&] { r = run_cli_until({"run", "--board", dir + "/board.yaml", "--json"}, stop, 60000, dir); });
  const bool listening = modbus::wait_for_listener(port);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // a few frames estimated
  const modbus::CommandResult poll =
      listening ? modbus::run_command("mbpoll -m tcp -a 1 -p " + std::to_string(port) + " -t 4:float -B -r 39 -c 7 -1 127.0.0.1 2>&1")
                : modbus::CommandResult{};
  stop.store(true);
  cli.join();
  ASSERT_TRUE(listening) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(poll.status, 0) << poll.output;
  std::vector<double> v;
  std::istringstream in(poll.output);
  for (std::string line; std::getline(in, line);) {  // mbpoll prints "[39]: \t123.456" per value
    const auto colon = line.find("]:");
    if (line.rfind('[', 0) == 0 && colon != std::string::npos) v.push_back(std::stod(line.substr(colon + 2)));
  }
  ASSERT_EQ(v.size(), 7u) << poll.output;
  const Eigen::Vector3d mm(v[0], v[1], v[2]);
  EXPECT_LT((mm / 1000.0 - truth.translation()).norm(), 0.01 * truth.translation().norm()) << mm.transpose();
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-3);
  Eigen::Isometry3d read = Eigen::Isometry3d::Identity();
  read.linear() = q.normalized().toRotationMatrix();
  EXPECT_LT(rotation_error_deg(read, truth), 1.0);
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_GE(summary["usable"].get<int>(), 5) << r.out;
}

// Bad images: one of another size than K.yaml (the estimator refuses it: status fault, counted,
// one warning line) and a truncated PNG (the source skips it: corrupt, counted). Neither stops
// the run nor produces a pose; the good view still does.
TEST_F(RunnerCamera, BadImagesAreCountedAndNeverGiveAPose) {
  const std::string dir = scratch_dir("runner-camera-bad");
  std::filesystem::create_directories(dir + "/views");
  ASSERT_TRUE(cv::imwrite(dir + "/views/a_good.png", render(tmpl_, kPoses[0])));
  cv::Mat small;
  cv::resize(render(tmpl_, kPoses[0]), small, cv::Size(320, 240));
  ASSERT_TRUE(cv::imwrite(dir + "/views/b_small.png", small));
  const std::string png = read_bytes(dir + "/views/a_good.png");
  write_bytes(dir + "/views/c_truncated.png", png.substr(0, png.size() / 3));
  write_bytes(dir + "/board.yaml", board(dir, "", ""));

  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml", "--json"}, 60000, -1, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_EQ(summary["frames"], 2) << r.out;
  EXPECT_EQ(summary["estimator_errors"], 1) << r.out;
  EXPECT_EQ(summary["corrupt"], 1) << r.out;
  EXPECT_NE(r.err.find("estimator refused an image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("c_truncated.png"), std::string::npos) << r.err;
  const std::vector<CsvPose> rows = read_pose_csv(dir + "/poses.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].status, "ok");
  EXPECT_EQ(rows[1].status, "fault");
  EXPECT_TRUE(rows[1].T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(rows[2].status, "lost");
}

// The shipped board: its views were rendered by boards/host-sim-camera/data/make_views.py at the
// poses in views/poses.csv (numpy, an independent renderer); every estimate matches its view's.
TEST(RunnerCameraBoard, HostSimCameraEstimatesThePosesItsViewsWereRenderedAt) {
  const std::string dir = scratch_dir("runner-camera-shipped");
  const std::string data = std::string(EDGEPOSE_SOURCE_DIR) + "/boards/host-sim-camera/data";
  const CliResult r = run_cli({"run", "--board", data + "/../board.yaml", "--max-frames", "12", "--json"}, 60000, -1, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<CsvPose> rows = read_pose_csv(dir + "/out/host-sim-camera-poses.csv");
  std::istringstream truth(read_bytes(data + "/views/poses.csv"));
  std::string line;
  std::getline(truth, line);  // view,rx_deg,ry_deg,rz_deg,tx_m,ty_m,tz_m
  std::size_t i = 0;
  for (; std::getline(truth, line); ++i) {
    std::vector<double> v;
    std::stringstream ss(line.substr(line.find(',') + 1));
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 6u) << line;
    ASSERT_LT(i, rows.size());
    const Eigen::Isometry3d T = pose(v[0], v[1], v[2], v[3], v[4], v[5]);
    SCOPED_TRACE(line);
    EXPECT_EQ(rows[i].status, "ok");
    EXPECT_LT((rows[i].T.translation() - T.translation()).norm(), 0.01 * T.translation().norm());
    EXPECT_LT(rotation_error_deg(rows[i].T, T), 1.0);
  }
  EXPECT_EQ(i, 12u);
}

// A board whose estimator reads images but whose input gives scans is refused at load, saying so.
TEST_F(RunnerCamera, AnImageEstimatorOnAScanSourceIsAOneLineBoardError) {
  const std::string dir = scratch_dir("runner-camera-role");
  std::string yaml = board(dir, "", "");
  yaml.replace(yaml.find("backend: replay-images"), 22, "backend: replay-pcd");
  write_bytes(dir + "/board.yaml", yaml);
  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml"}, 30000, -1, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("estimator.input: planar-target reads images, got source 'cam' (replay-pcd) which gives scans"),
            std::string::npos) << r.err;
}

}  // namespace
}  // namespace edgepose::test
