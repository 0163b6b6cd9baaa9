// SPDX-License-Identifier: Apache-2.0
// The simulated cell end to end: `edgepose binpick render` a training and a test set, `train`
// the paper's regression on the first, `locate` the second, and compare with the renderer's
// exact poses (labels.csv: ground truth by construction, not by the code under test). Prints
// the per-axis RMSE and the pick success (position within 2 mm and U within 1 deg) beside the
// paper's figures; asserts bounds that a broken feature or fit would miss. Plus bad input:
// an unlabelled image, an empty bin (found false), an image of the wrong size, a truncated file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_process.hpp"
#include "test_files.hpp"

#ifndef BINPICK_TRAIN_COUNT
#define BINPICK_TRAIN_COUNT 40
#define BINPICK_TEST_COUNT 15
#endif

namespace edgepose::test {
namespace {

using nlohmann::json;

std::map<std::string, std::array<double, 6>> read_labels(const std::string& path) {
  std::map<std::string, std::array<double, 6>> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header image,X,Y,Z,U,V,W
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string name, v;
    std::getline(s, name, ',');
    std::array<double, 6> p{};
    for (double& x : p) {
      std::getline(s, v, ',');
      x = std::stod(v);
    }
    out[name] = p;
  }
  return out;
}

std::string base(const std::string& p) { return p.substr(p.find_last_of('/') + 1); }

// Bad input, on the sets and the model of the main test (one render for both: ctest runs each
// test case in its own process).
void check_bad_input(const std::string& dir_) {
  // An image in the folder without a labels row (empty.png): a clear error naming it.
  CliResult r = run_cli({"binpick", "train", "--images", dir_ + "/test", "--labels", dir_ + "/test/labels.csv", "--out",
                         dir_ + "/m2.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no row for image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("empty.png"), std::string::npos) << r.err;

  // A K.yaml of another size than the image: one line, exit 2.
  const std::string k2 = dir_ + "/K_small.yaml";
  write_bytes(k2, "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
                  "   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
                  "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n");
  const std::string model = dir_ + "/model.json";
  if (std::ifstream(model).good()) {
    r = run_cli({"binpick", "locate", "--method", "regression", "--model", model, "--camera", k2, dir_ + "/test/img_0000.png", "--json"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("1920 x 1374"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("640 x 480"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    // A truncated image file: a clear error, no pose.
    const std::string bytes = read_bytes(dir_ + "/test/img_0000.png");
    write_bytes(dir_ + "/cut.png", bytes.substr(0, 100));
    r = run_cli({"binpick", "locate", "--method", "regression", "--model", model, "--camera", dir_ + "/test/K.yaml",
                 dir_ + "/cut.png", "--json"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("cannot read image"), std::string::npos) << r.err;
  }
  // An unknown method and a missing model.
  r = run_cli({"binpick", "locate", "--method", "magic", "--camera", dir_ + "/test/K.yaml", "x.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--method must be one of: regression"), std::string::npos) << r.err;
  r = run_cli({"binpick", "locate", "--method", "regression", "--model", dir_ + "/none.json", "--camera", dir_ + "/test/K.yaml", "x.png"});
  EXPECT_EQ(r.exit_code, 2);
  // A labels row with a non-number.
  write_bytes(dir_ + "/bad_labels.csv", "image,X,Y,Z,U,V,W\nimg_0000.png,1,2,three,4,5,6\n");
  r = run_cli({"binpick", "train", "--images", dir_ + "/train", "--labels", dir_ + "/bad_labels.csv", "--out", dir_ + "/m3.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 2, column 4 (Z): 'three' is not a finite number"), std::string::npos) << r.err;
}


class BinpickCell : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = scratch_dir("binpick_train");
    const std::string n_train = std::to_string(BINPICK_TRAIN_COUNT), n_test = std::to_string(BINPICK_TEST_COUNT);
    render_train_ = run_cli({"binpick", "render", "--out", dir_ + "/train", "--count", n_train, "--seed", "11"}, 600000);
    render_test_ = run_cli({"binpick", "render", "--out", dir_ + "/test", "--count", n_test, "--seed", "22", "--empty"}, 600000);
  }
  static std::string dir_;
  static CliResult render_train_, render_test_;
};
std::string BinpickCell::dir_;
CliResult BinpickCell::render_train_, BinpickCell::render_test_;

TEST_F(BinpickCell, TrainLocateCompareWithThePaperAndBadInput) {
  ASSERT_EQ(render_train_.exit_code, 0) << render_train_.err;
  ASSERT_EQ(render_test_.exit_code, 0) << render_test_.err;
  const std::string model = dir_ + "/model.json";
  const CliResult train = run_cli({"binpick", "train", "--images", dir_ + "/train", "--labels", dir_ + "/train/labels.csv",
                                   "--out", model, "--select", "both"}, 300000);
  ASSERT_EQ(train.exit_code, 0) << train.err;
  std::printf("%s\n", train.out.c_str());
  // The table: one row per axis with R^2; the paper's lowest is Z (0.82), highest U (0.999).
  std::map<std::string, double> r2;
  std::istringstream rows(train.out);
  for (std::string line; std::getline(rows, line);) {
    char axis[8], unit[8];
    double mse, rmse, mae, r, adj;
    if (std::sscanf(line.c_str(), "%7s %7s %lf %lf %lf %lf %lf", axis, unit, &mse, &rmse, &mae, &r, &adj) == 7) r2[axis] = r;
  }
  ASSERT_EQ(r2.size(), 6U) << train.out;
  EXPECT_GT(r2["U"], 0.95);
  EXPECT_GT(r2["X"], 0.95);
  EXPECT_GT(r2["Y"], 0.95);
  EXPECT_GT(r2["Z"], 0.5);

  std::vector<std::string> args = {"binpick", "locate", "--method", "regression", "--model", model, "--camera",
                                   dir_ + "/test/K.yaml", "--cell", dir_ + "/test/cell.yaml", "--json",
                                   dir_ + "/test/empty.png"};
  const auto labels = read_labels(dir_ + "/test/labels.csv");
  for (const auto& [name, pose] : labels) args.push_back(dir_ + "/test/" + name);
  const CliResult loc = run_cli(args, 300000);
  ASSERT_EQ(loc.exit_code, 0) << loc.err;
  std::array<double, 6> sq{};
  int n = 0, success = 0, empty_seen = 0;
  std::map<std::string, json> camera_T;  // per image, for the hand-eye check below
  std::istringstream lines(loc.out);
  for (std::string line; std::getline(lines, line);) {
    const json j = json::parse(line);
    const std::string name = base(j["image"].get<std::string>());
    if (name == "empty.png") {
      EXPECT_FALSE(j["found"].get<bool>());
      EXPECT_EQ(j["status"], "no_block");
      EXPECT_TRUE(j["T"].is_null());
      ++empty_seen;
      continue;
    }
    ASSERT_TRUE(j["found"].get<bool>()) << line;
    std::array<double, 6> t = labels.at(name);
    const auto p = j["xyzuvw"].get<std::vector<double>>();
    if (std::abs(p[3] - t[3]) > 90) t = {t[0], t[1], t[2], t[3], -t[4], -t[5]};  // the half-turn twin
    std::array<double, 6> e{};
    for (int a = 0; a < 6; ++a) e[a] = p[a] - t[a];
    e[3] = std::remainder(e[3], 180.0);
    for (int a = 0; a < 6; ++a) sq[a] += e[a] * e[a];
    ++n;
    if (std::hypot(e[0], e[1], e[2]) <= 2.0 && std::abs(e[3]) <= 1.0) ++success;
    // T is camera-from-block: a rotation, and its translation is the stage position seen from
    // the camera 500 mm above (cell.yaml): z = 0.5 m - Z.
    const auto T = j["T"];
    EXPECT_NEAR(T[2][3].get<double>(), 0.5 - p[2] / 1000.0, 1e-9);
    camera_T[name] = T;
  }
  EXPECT_EQ(empty_seen, 1);
  ASSERT_EQ(n, static_cast<int>(labels.size()));
  std::array<double, 6> rmse{};
  for (int a = 0; a < 6; ++a) rmse[a] = std::sqrt(sq[a] / n);
  std::printf("test set (%d images): RMSE X %.3f Y %.3f Z %.3f mm, U %.3f V %.3f W %.3f deg; success %d/%d = %.0f %%\n", n,
              rmse[0], rmse[1], rmse[2], rmse[3], rmse[4], rmse[5], success, n, 100.0 * success / n);
  std::printf("paper: R^2 0.82 (Z) .. 0.999 (U), RMSE ~1 .. 3.9 mm, 89 %% pick success\n");
  EXPECT_LT(rmse[0], 2.0);
  EXPECT_LT(rmse[1], 2.0);
  EXPECT_LT(rmse[2], 4.0);
  EXPECT_LT(rmse[3], 1.0);
  EXPECT_GE(success, n / 2);

  // With a hand-eye file the pose goes on into the robot base: T = T_base_cam * T_cam_block and
  // xyzuvw its X/Y/Z in mm. T_base_cam chosen by hand: a quarter turn about z, then a shift.
  write_bytes(dir_ + "/HE.yaml",
              "%YAML:1.0\n---\nT: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
              "   data: [ 0., -1., 0., 0.3, 1., 0., 0., -0.2, 0., 0., 1., 0.8, 0., 0., 0., 1. ]\n");
  const std::string first = labels.begin()->first;
  const CliResult he = run_cli({"binpick", "locate", "--method", "regression", "--model", model, "--camera", dir_ + "/test/K.yaml",
                                "--cell", dir_ + "/test/cell.yaml", "--hand-eye", dir_ + "/HE.yaml", "--json",
                                dir_ + "/test/" + first}, 60000);
  ASSERT_EQ(he.exit_code, 0) << he.err;
  const json jb = json::parse(he.out.substr(0, he.out.find('\n')));
  EXPECT_EQ(jb["frame"], "base");
  const json& Tc = camera_T.at(first);
  const double base_x = -Tc[1][3].get<double>() + 0.3, base_y = Tc[0][3].get<double>() - 0.2, base_z = Tc[2][3].get<double>() + 0.8;
  EXPECT_NEAR(jb["T"][0][3].get<double>(), base_x, 1e-9);
  EXPECT_NEAR(jb["T"][1][3].get<double>(), base_y, 1e-9);
  EXPECT_NEAR(jb["T"][2][3].get<double>(), base_z, 1e-9);
  EXPECT_NEAR(jb["xyzuvw"][0].get<double>(), 1000.0 * base_x, 1e-6);
  EXPECT_NEAR(jb["xyzuvw"][2].get<double>(), 1000.0 * base_z, 1e-6);
  const CliResult no_cell = run_cli({"binpick", "locate", "--method", "regression", "--model", model, "--camera",
                                     dir_ + "/test/K.yaml", "--hand-eye", dir_ + "/HE.yaml", dir_ + "/test/" + first});
  EXPECT_EQ(no_cell.exit_code, 2);
  EXPECT_NE(no_cell.err.find("--cell"), std::string::npos) << no_cell.err;
  check_bad_input(dir_);
}

}  // namespace
}  // namespace edgepose::test
