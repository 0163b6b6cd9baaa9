// SPDX-License-Identifier: Apache-2.0
// The lidar-odometry commands end to end: tunnel-sim -> odometry -> eval-traj, pcap input,
// and their one-line errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli_process.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

int lines(const std::string& path) { return line_count(read_bytes(path)); }

TEST(OdometryCli, SimulatedSequenceRoundTrip) {
  const std::string dir = scratch_dir("odometry-cli");
  const CliResult sim = run_cli({"tunnel-sim", "--preset", "features", "--sweeps", "8", "--out", dir + "/seq"}, 60000);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(lines(dir + "/seq/poses.txt"), 8);
  const CliResult odo = run_cli({"odometry", "--input", dir + "/seq", "--output", dir + "/est.txt", "--json"}, 60000);
  ASSERT_EQ(odo.exit_code, 0) << odo.err;
  EXPECT_NE(odo.out.find("\"frames\": 8"), std::string::npos) << odo.out;
  EXPECT_NE(odo.out.find("\"ms_p99\": "), std::string::npos);
  EXPECT_EQ(lines(dir + "/est.txt"), 8) << "one pose line per sweep";
  EXPECT_EQ(read_bytes(dir + "/est.txt").rfind("1.000000000e+00 0.000000000e+00 0.000000000e+00 0.000000000e+00", 0), 0U)
      << "the first line is identity";
  const CliResult eval = run_cli({"eval-traj", "--estimate", dir + "/est.txt", "--ground-truth", dir + "/seq/poses.txt", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("\"ate_rmse_aligned_m\": "), std::string::npos) << eval.out;
}

// The features roadway with motion distortion, the default method and mode, against the
// simulator's exact poses. Under qemu-user a sweep takes about a second, so the emulated build
// flies a shorter stretch, where a percentage of a 5 m path is a looser check.
TEST(OdometryCli, FeaturesTunnelStaysWithinTheAccuracyTarget) {
  const bool emulated = !std::string(EDGEPOSE_CLI_EMULATOR).empty();
  const std::string sweeps = emulated ? "25" : "100";
  const double max_ate_pct = emulated ? 1.0 : 0.15;  // issue 3: <= 0.15 % of path length
  const std::string dir = scratch_dir("odometry-accuracy");
  ASSERT_EQ(run_cli({"tunnel-sim", "--preset", "features", "--sweeps", sweeps, "--out", dir + "/seq"}, 120000).exit_code, 0);
  const CliResult odo = run_cli({"odometry", "--input", dir + "/seq", "--output", dir + "/est.txt", "--json"}, 300000);
  ASSERT_EQ(odo.exit_code, 0) << odo.err;
  const CliResult eval = run_cli({"eval-traj", "--estimate", dir + "/est.txt", "--ground-truth", dir + "/seq/poses.txt", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const std::size_t at = eval.out.find("\"ate_aligned_pct\": ");
  ASSERT_NE(at, std::string::npos) << eval.out;
  const double ate_pct = std::stod(eval.out.substr(at + 19));
  std::printf("features tunnel, %s sweeps: ATE %.3f %% of path (%s)\n", sweeps.c_str(), ate_pct, odo.out.c_str());
  EXPECT_LT(ate_pct, max_ate_pct);
}

double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  EXPECT_NE(at, std::string::npos) << key << " in " << json;
  return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size() + 4));
}

// Simulates `sweeps` sweeps of the featureless box (seed empty: the simulator's default)
// into DIR/seq and returns DIR, or "" on failure.
std::string simulate_box(const std::string& tag, const std::string& seed, const std::string& sweeps) {
  const std::string dir = scratch_dir(tag + seed);
  std::vector<std::string> sim = {"tunnel-sim", "--preset", "featureless", "--sweeps", sweeps, "--out", dir + "/seq"};
  if (!seed.empty()) sim.insert(sim.end(), {"--seed", seed});
  return run_cli(sim, 120000).exit_code == 0 ? dir : std::string();
}

std::string seed_name(const ::testing::TestParamInfo<const char*>& p) {
  return p.param[0] != '\0' ? std::string("seed") + p.param : std::string("default_seed");
}

// The smooth featureless box constrains nothing along its axis: with a flight controller's
// motion estimate (tunnel-sim's prior.txt: 5 % long, noisy) every sweep after the first is
// flagged degenerate, the along-axis motion is the prior's (so the error is the prior's, not
// a slide), and the estimate never steps backwards or stands still. Seed 9's floor normals
// ahead once gave the axis a false constraint: without the prior's gate it stood still and
// stepped back from sweep 8 (docs/lidar-odometry.md).
class FeaturelessBox : public ::testing::TestWithParam<const char*> {};

TEST_P(FeaturelessBox, IsFlaggedAndHoldsTheExternalPrior) {
  const bool emulated = !std::string(EDGEPOSE_CLI_EMULATOR).empty();
  const std::string sweeps = emulated ? "15" : "60";
  const std::string seed = GetParam();  // empty: the simulator's default
  const std::string dir = simulate_box("odometry-featureless", seed, sweeps);
  ASSERT_FALSE(dir.empty());
  const CliResult odo = run_cli({"odometry", "--input", dir + "/seq", "--prior", dir + "/seq/prior.txt", "--output",
                                 dir + "/est.txt", "--json"}, 300000);
  ASSERT_EQ(odo.exit_code, 0) << odo.err;
  const CliResult est = run_cli({"eval-traj", "--estimate", dir + "/est.txt", "--ground-truth", dir + "/seq/poses.txt", "--json"});
  const CliResult prior = run_cli({"eval-traj", "--estimate", dir + "/seq/prior.txt", "--ground-truth", dir + "/seq/poses.txt", "--json"});
  ASSERT_EQ(est.exit_code, 0) << est.err;
  ASSERT_EQ(prior.exit_code, 0) << prior.err;
  std::printf("featureless box seed '%s', %s sweeps: %s\n  estimate %s\n  prior %s\n", seed.c_str(), sweeps.c_str(),
              odo.out.c_str(), est.out.c_str(), prior.out.c_str());
  const double frames = json_number(odo.out, "frames");
  EXPECT_GE(json_number(odo.out, "degenerate_frames"), 0.8 * (frames - 1));
  EXPECT_EQ(json_number(est.out, "backward_steps"), 0.0);
  EXPECT_EQ(json_number(est.out, "stalled_steps"), 0.0);
  EXPECT_LT(json_number(est.out, "ate_aligned_pct"), 1.25 * json_number(prior.out, "ate_aligned_pct"));
}

// Without a prior nothing can give the motion along the axis, but the registration must
// still say so and must not slide: the probe of its cost (constraint_probe.hpp) finds the
// axis's constraint an artefact of the floor's normals, and a weak translation that no
// trusted motion has measured keeps the constant-velocity guess (LidarOdometry::gate). The
// drone flies from the first sweep, so the estimate stands still, flagged on every sweep.
// Before that start-up hold these seeds stepped back 0, 0, 2, 7, 4, 1 and 6 times in 60
// sweeps; seed 37 still 3 times with it, until what a direction let go catches up on was no
// longer kept as a velocity (docs/lidar-odometry.md). Under emulation (aarch64) at most
// 10 %: its rounding differs, and which seed steps where moves with the last bit; 60 sweeps
// there too, the first 15 are the hardest.
class FeaturelessBoxWithoutPrior : public ::testing::TestWithParam<const char*> {};

TEST_P(FeaturelessBoxWithoutPrior, IsFlaggedAndNeverStepsBack) {
  const bool emulated = !std::string(EDGEPOSE_CLI_EMULATOR).empty();
  const std::string seed = GetParam();
  const std::string dir = simulate_box("odometry-featureless-noprior", seed, "60");
  ASSERT_FALSE(dir.empty());
  const CliResult odo = run_cli({"odometry", "--input", dir + "/seq", "--output", dir + "/est.txt", "--json"}, 600000);
  ASSERT_EQ(odo.exit_code, 0) << odo.err;
  const CliResult est = run_cli({"eval-traj", "--estimate", dir + "/est.txt", "--ground-truth", dir + "/seq/poses.txt", "--json"});
  ASSERT_EQ(est.exit_code, 0) << est.err;
  std::printf("featureless box seed '%s' without a prior, 60 sweeps: %s\n  estimate %s\n", seed.c_str(), odo.out.c_str(),
              est.out.c_str());
  const double sweeps = json_number(odo.out, "frames") - 1;
  EXPECT_GE(json_number(odo.out, "degenerate_frames"), (emulated ? 0.8 : 1.0) * sweeps);
  EXPECT_LE(json_number(est.out, "backward_steps"), emulated ? 0.1 * sweeps : 0.0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, FeaturelessBoxWithoutPrior, ::testing::Values("", "3", "5", "9", "17", "31", "37"), seed_name);

INSTANTIATE_TEST_SUITE_P(Seeds, FeaturelessBox, ::testing::Values("", "9"), seed_name);

// A prior file must cover every sweep.
TEST(OdometryCli, APriorShorterThanTheInputIsAClearError) {
  const std::string dir = scratch_dir("odometry-short-prior");
  ASSERT_EQ(run_cli({"tunnel-sim", "--preset", "features", "--sweeps", "3", "--out", dir + "/seq"}, 60000).exit_code, 0);
  write_bytes(dir + "/prior.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0.2 0 1 0 0 0 0 1 0\n");
  const CliResult odo = run_cli({"odometry", "--input", dir + "/seq", "--prior", dir + "/prior.txt", "--output", dir + "/est.txt"});
  EXPECT_EQ(odo.exit_code, 2);
  EXPECT_NE(odo.err.find("--prior: 2 poses, but the input has more sweeps"), std::string::npos) << odo.err;
  write_bytes(dir + "/bad.txt", "1 0 0\n");
  const CliResult bad = run_cli({"odometry", "--input", dir + "/seq", "--prior", dir + "/bad.txt", "--output", dir + "/est.txt"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.txt"), std::string::npos) << bad.err;
}

TEST(OdometryCli, RealVelodyneAndOusterCaptures) {
  const std::string dir = scratch_dir("odometry-pcap");
  const CliResult vlp = run_cli({"odometry", "--input", shared_data("lidar_pcap/velodyne_vlp16.pcap"), "--output",
                                 dir + "/vlp.txt", "--json"}, 60000);
  ASSERT_EQ(vlp.exit_code, 0) << vlp.err;
  EXPECT_NE(vlp.out.find("\"frames\": 2"), std::string::npos) << vlp.out;  // ~1.1 revolutions cut at 0 deg
  const CliResult os1 = run_cli({"odometry", "--input", shared_data("lidar_pcap/ouster_os1_64_legacy.pcap"), "--lidar", "os1",
                                 "--meta", shared_data("lidar_pcap/ouster_os1_64_legacy.json"), "--output", dir + "/os1.txt", "--json"},
                                60000);
  ASSERT_EQ(os1.exit_code, 0) << os1.err;
  EXPECT_NE(os1.out.find("\"frames\": 3"), std::string::npos) << os1.out;
}

TEST(OdometryCli, BadInputsAreOneLineUsageErrors) {
  const std::string dir = scratch_dir("odometry-bad");
  auto one_line = [](const CliResult& r, const std::string& mention) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
  };
  one_line(run_cli({"odometry", "--input", dir + "/none", "--output", dir + "/o.txt"}), dir + "/none");
  one_line(run_cli({"odometry", "--input", dir, "--output", dir + "/o.txt", "--method", "magic"}), "--method");
  write_bytes(dir + "/c.yaml", "voxel_m: -1\n");
  one_line(run_cli({"odometry", "--input", dir, "--output", dir + "/o.txt", "--config", dir + "/c.yaml"}), "c.yaml: voxel_m");
  one_line(run_cli({"odometry", "--input", shared_data("lidar_pcap/velodyne_vlp16.pcap"), "--lidar", "os1", "--output", dir + "/o.txt"}),
           "--meta");
  write_bytes(dir + "/e.txt", "1 0 0 0 0 1 0 0 0 0 1\n");
  one_line(run_cli({"eval-traj", "--estimate", dir + "/e.txt", "--ground-truth", dir + "/e.txt"}), "e.txt:1: value 12 of 12");
  one_line(run_cli({"tunnel-sim", "--preset", "cave", "--out", dir}), "--preset");
}

}  // namespace
}  // namespace edgepose::test
