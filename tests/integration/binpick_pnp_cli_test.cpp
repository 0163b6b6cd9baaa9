// SPDX-License-Identifier: Apache-2.0
// edgepose binpick locate --method pnp end to end: images rendered by `edgepose binpick render`,
// the cell's T_cam_stage inverted into a hand-eye file, one JSON line per image checked against
// labels.csv (the renderer's exact poses), the empty bin, and bad input (wrong size, truncated
// file, bad hand-eye file): one line and exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "cli_process.hpp"
#include "edgepose/binpick_sim/dataset.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

TEST(BinpickPnpCli, RenderedImagesGiveTheLabelledPosesInTheBaseFrame) {
  const std::string dir = scratch_dir("binpick_pnp_cli");
  const CliResult render = run_cli({"binpick", "render", "--out", dir, "--count", "4", "--seed", "5", "--jobs", "2", "--empty"}, 120000);
  ASSERT_EQ(render.exit_code, 0) << render.err;
  // Hand-eye: T_base_cam with the stage as the robot base (cell.yaml holds T_cam_stage_m).
  cv::Mat T_cam_stage;
  {
    cv::FileStorage fs(dir + "/cell.yaml", cv::FileStorage::READ);
    fs["T_cam_stage_m"] >> T_cam_stage;
  }
  ASSERT_EQ(T_cam_stage.rows, 4);
  const std::string he = dir + "/HE.yaml";
  {
    cv::FileStorage fs(he, cv::FileStorage::WRITE);
    fs << "T" << cv::Mat(T_cam_stage.inv());
  }
  std::ifstream lf(dir + "/labels.csv");
  const std::string text((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  auto labels = binpick_sim::parse_labels(text, "labels.csv");
  ASSERT_TRUE(labels.has_value()) << labels.error().message();
  ASSERT_EQ(labels->size(), 4u);
  std::vector<std::string> args = {"binpick", "locate", "--method", "pnp", "--camera", dir + "/K.yaml", "--hand-eye", he};
  for (const auto& row : *labels) args.push_back(dir + "/" + row.image);
  args.push_back(dir + "/empty.png");
  args.push_back("--json");
  const CliResult cli = run_cli(args, 60000);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto lines = json_lines(cli.out);
  ASSERT_EQ(lines.size(), 5u) << cli.out;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& j = lines[i];
    const binpick_sim::BlockPose& t = (*labels)[i].pose;
    ASSERT_TRUE(j["found"].get<bool>()) << j.dump();
    EXPECT_EQ(j["frame"], "base");
    EXPECT_EQ(j["status"], "found");
    ASSERT_EQ(j["T"].size(), 4u);
    const auto n = j["xyzuvw"].get<std::vector<double>>();
    double du = n[3] - t.u_deg;
    while (du > 90.0) du -= 180.0;
    while (du <= -90.0) du += 180.0;
    EXPECT_NEAR(n[0], t.x_mm, 0.5) << j.dump();
    EXPECT_NEAR(n[1], t.y_mm, 0.5) << j.dump();
    EXPECT_NEAR(n[2], t.z_mm, 1.0) << j.dump();
    EXPECT_NEAR(du, 0.0, 0.3) << j.dump();
    EXPECT_GT(n[3], -90.0);
    EXPECT_LE(n[3], 90.0);
    // T's translation (m) is xyz (mm).
    EXPECT_NEAR(j["T"][0][3].get<double>() * 1e3, n[0], 1e-6);
  }
  EXPECT_FALSE(lines[4]["found"].get<bool>());
  EXPECT_EQ(lines[4]["status"], "no_blob");
  EXPECT_TRUE(lines[4]["T"].is_null());

  // Without a hand-eye: the camera frame.
  const CliResult cam = run_cli({"binpick", "locate", "--method", "pnp", "--camera", dir + "/K.yaml",
                                 dir + "/" + (*labels)[0].image, "--json"});
  ASSERT_EQ(cam.exit_code, 0) << cam.err;
  EXPECT_EQ(json_lines(cam.out).at(0)["frame"], "camera");

  // Bad input: each one line on stderr, exit 2, no pose printed.
  cv::imwrite(dir + "/small.png", cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)));
  {
    std::ifstream src(dir + "/" + (*labels)[0].image, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  std::ofstream(dir + "/bad_he.yaml") << "%YAML:1.0\nT: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [1,0,0,0,1,0,0,0,1]\n";
  struct Bad {
    std::vector<std::string> args;
    const char* says;
  };
  const std::vector<Bad> bad = {
      {{"--camera", dir + "/K.yaml", dir + "/small.png"}, "640 x 480"},
      {{"--camera", dir + "/K.yaml", dir + "/cut.png"}, "cut.png"},
      {{"--camera", dir + "/K.yaml", "--hand-eye", dir + "/bad_he.yaml", dir + "/empty.png"}, "4x4"},
      {{"--camera", dir + "/K.yaml", "--hand-eye", dir + "/none.yaml", dir + "/empty.png"}, "none.yaml"},
  };
  for (const Bad& b : bad) {
    std::vector<std::string> a = {"binpick", "locate", "--method", "pnp"};
    a.insert(a.end(), b.args.begin(), b.args.end());
    a.push_back("--json");
    const CliResult r = run_cli(a);
    EXPECT_EQ(r.exit_code, 2) << b.says;
    // One line of ours; a truncated PNG also makes libpng print "libpng error: Read Error"
    // itself inside cv::imread (the CLI's image reading, not the estimator).
    std::size_t ours = 0;
    for (std::size_t at = r.err.find("edgepose binpick locate:"); at != std::string::npos;
         at = r.err.find("edgepose binpick locate:", at + 1)) {
      ++ours;
    }
    EXPECT_EQ(ours, 1u) << r.err;
    EXPECT_LE(line_count(r.err), 2) << r.err;
    EXPECT_NE(r.err.find(b.says), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
}  // namespace edgepose::test
