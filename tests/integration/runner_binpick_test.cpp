// SPDX-License-Identifier: Apache-2.0
// `edgepose run` with the binpick-pnp estimator: views of the block rendered by `edgepose
// binpick render` (tools/binpick_sim, a ray-traced scene independent of the estimator) ->
// replay-images -> binpick-pnp -> the pose-file CSV. The expected poses are the renderer's own
// camera-from-block poses (its poses.csv); an image of the empty bin gives no_target.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"
#include "runner_camera_scene.hpp"

namespace edgepose::test {
namespace {

using namespace camera;

constexpr int kViews = 6;

// poses.csv: image,T00..T33 (camera-from-block, m, row-major), one row per rendered image.
std::vector<Eigen::Isometry3d> read_truth(const std::string& path) {
  std::vector<Eigen::Isometry3d> out;
  std::istringstream in(read_bytes(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line.substr(line.find(',') + 1));
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() != 16) continue;
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
    out.emplace_back(M);
  }
  return out;
}

TEST(RunnerBinpick, RenderedBlocksGiveTheirPosesAndTheEmptyBinGivesNone) {
  const std::string dir = scratch_dir("runner-binpick");
  const CliResult render = run_cli({"binpick", "render", "--out", dir + "/render", "--count", std::to_string(kViews), "--empty"},
                                   120000, -1, dir);
  ASSERT_EQ(render.exit_code, 0) << render.err;
  // Only the images in the replayed folder; the empty bin last, so sequence i is img_000i.
  std::filesystem::create_directories(dir + "/views");
  for (int i = 0; i < kViews; ++i) {
    const std::string name = "img_000" + std::to_string(i) + ".png";
    std::filesystem::rename(dir + "/render/" + name, dir + "/views/" + name);
  }
  std::filesystem::rename(dir + "/render/empty.png", dir + "/views/z_empty.png");
  const std::vector<Eigen::Isometry3d> truth = read_truth(dir + "/render/poses.csv");
  ASSERT_EQ(truth.size(), static_cast<std::size_t>(kViews));

  write_bytes(dir + "/board.yaml",
              "board: binpick-test\narch: x86_64\ncapacities: {buffers: 2}\n"
              "sources:\n  cam:\n    backend: replay-images\n    path: views\n"
              "estimator:\n  kind: binpick-pnp\n  input: cam\n"
              "  binpick_pnp:\n    intrinsics: render/K.yaml\n    block_size_mm: [144, 20, 6.5]\n"
              "outputs:\n  - kind: pose-file\n    path: poses.csv\n"
              "runner: {status_period_ms: 200, acquire_timeout_ms: 2000, watchdog_ms: 5000}\n");
  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml", "--json"}, 60000, -1, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out.substr(r.out.rfind('{')));
  EXPECT_EQ(summary["frames"], kViews + 1) << r.out;
  EXPECT_EQ(summary["end"], "end of data");
  EXPECT_EQ(summary["estimator_errors"], 0);

  const std::vector<CsvPose> rows = read_pose_csv(dir + "/poses.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kViews + 2)) << "the views, the empty bin and the final lost";
  // The block looks the same turned 180 deg about its z (block_pose_frames.hpp): the estimator
  // reports one of the two, so each estimate is compared with the nearer of truth and truth * Rz(pi).
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < kViews; ++i) {
    SCOPED_TRACE("view " + std::to_string(i));
    const CsvPose& row = rows[static_cast<std::size_t>(i)];
    EXPECT_EQ(row.status, "ok");
    EXPECT_EQ(row.parent, "cam");
    EXPECT_EQ(row.child, "block");
    EXPECT_EQ(row.sequence, static_cast<std::uint64_t>(i));
    const Eigen::Isometry3d& T = truth[static_cast<std::size_t>(i)];
    const double rot = std::min(rotation_error_deg(row.T, T), rotation_error_deg(row.T, T * turn));
    const double mm = (row.T.translation() - T.translation()).norm() * 1000.0;  // the origin lies on z: both agree
    EXPECT_LT(mm, 1.0) << row.T.translation().transpose() << " vs " << T.translation().transpose();
    EXPECT_LT(rot, 0.2);
    std::printf("view %d: %.3f mm, %.3f deg\n", i, mm, rot);
  }
  const CsvPose& empty = rows[kViews];
  EXPECT_EQ(empty.status, "no_target");  // never a pose without a block
  EXPECT_TRUE(empty.T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(rows[kViews + 1].status, "lost");  // the stream ended
}

// A binpick-pnp board without its section, or with a malformed block size, is a one-line error.
TEST(RunnerBinpick, ABadBinpickSectionIsAOneLineBoardError) {
  const std::string dir = scratch_dir("runner-binpick-bad");
  std::filesystem::create_directories(dir + "/views");
  const std::string head = "board: binpick-test\narch: x86_64\nsources:\n  cam:\n    backend: replay-images\n    path: views\n"
                           "estimator:\n  kind: binpick-pnp\n  input: cam\n";
  const std::string tail = "outputs:\n  - kind: pose-file\n    path: poses.csv\n";
  const struct {
    std::string section, expected;
  } cases[] = {
      {"", "estimator.binpick_pnp: missing (binpick-pnp needs intrinsics)"},
      {"  binpick_pnp:\n    intrinsics: K.yaml\n    block_size_mm: [144, 20]\n",
       "estimator.binpick_pnp.block_size_mm: expected [length, width, height] in mm"},
      {"  binpick_pnp:\n    intrinsics: K.yaml\n    tilt_prior_deg: 90\n", "estimator.binpick_pnp.tilt_prior_deg: expected a number in"},
      {"  binpick_pnp:\n    block_size_mm: [144, 20, 6.5]\n", "estimator.binpick_pnp.intrinsics: missing"},
      {"  binpick_pnp:\n    intrinsics: K.yaml\n    hand_eye: no/such/HE.yaml\n", "no/such/HE.yaml"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expected);
    write_bytes(dir + "/board.yaml", head + c.section + tail);
    write_intrinsics(dir + "/K.yaml");
    const CliResult r = run_cli({"run", "--board", dir + "/board.yaml"}, 30000, -1, dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace edgepose::test
