// SPDX-License-Identifier: Apache-2.0
// The edgepose CLI end to end: exit codes, one-line errors that name the file and the problem,
// the host-sim run, and a clean stop on SIGTERM.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <vector>

#include "cli_process.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

std::string board(const std::string& name) { return std::string(EDGEPOSE_SOURCE_DIR) + "/boards/" + name + "/board.yaml"; }

constexpr const char* kHostSimPath = "path: ../../out/host-sim-tunnel/velodyne";

void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// The simulated roadway the host-sim board replays (the demo writes it with the same command).
const std::string& host_sim_tunnel() {
  static const std::string dir = [] {
    const std::string d = scratch_dir("cli-host-sim-tunnel");
    EXPECT_EQ(run_cli({"tunnel-sim", "--preset", "features", "--sweeps", "15", "--out", d}, 60000).exit_code, 0);
    return d;
  }();
  return dir;
}

// The host-sim board as a string that runs from any folder, its Modbus server on an ephemeral
// port (tests run in parallel; the shipped board's fixed 1502 would collide).
std::string host_sim_yaml() {
  std::string yaml = read_bytes(board("host-sim"));
  replace_once(yaml, kHostSimPath, "path: " + host_sim_tunnel() + "/velodyne");
  replace_once(yaml, "port: 1502", "port: 0");
  return yaml;
}

void expect_one_line_error(const CliResult& r, const std::string& must_mention) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.signal, 0) << "no crash";
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(must_mention), std::string::npos) << r.err;
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* cmd : {"run", "board", "cloud-info", "version"}) {
    const CliResult r = run_cli({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("usage: edgepose"), std::string::npos) << cmd;
  }
  const CliResult top = run_cli({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("cloud-info"), std::string::npos);
}

TEST(Cli, UnknownCommandsAndOptionsAreUsageErrors) {
  expect_one_line_error(run_cli({"fly"}), "unknown command 'fly'");
  expect_one_line_error(run_cli({"run", "--bored", "x"}), "unknown option --bored");
  expect_one_line_error(run_cli({"run"}), "--board BOARD.yaml is required");
}

TEST(Cli, VersionJsonIsOneObject) {
  const CliResult r = run_cli({"version", "--json"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("{\"version\": \"", 0), 0U) << r.out;
  EXPECT_EQ(line_count(r.out), 1);
}

TEST(Cli, HostSimRunsAndWritesOnePoseLinePerFrame) {
  const std::string dir = scratch_dir("cli-host-sim");
  write_bytes(dir + "/board.yaml", host_sim_yaml());
  const CliResult r = run_cli({"run", "--board", dir + "/board.yaml", "--max-frames", "12", "--json"}, 30000, -1, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"frames\": 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"end\": \"max_frames\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("host-sim: "), std::string::npos) << "a status line";
  std::istringstream csv(read_bytes(dir + "/out/host-sim-poses.csv"));
  std::string line;
  int ok = 0;
  int lost = 0;
  while (std::getline(csv, line)) {
    ok += line.find(",ok,") != std::string::npos;
    lost += line.find(",lost,") != std::string::npos;
  }
  EXPECT_EQ(ok, 12);
  EXPECT_EQ(lost, 1) << "the final status-only message";
  // The odometry's pose, not a placeholder: sweep 11 where the simulator flew. Height is the
  // weakest direction in the roadway (6 cm off here, docs/lidar-odometry.md): 10 cm allowed.
  const std::string row = read_bytes(dir + "/out/host-sim-poses.csv");
  const std::size_t at = row.find("\n11,");
  ASSERT_NE(at, std::string::npos);
  std::istringstream fields(row.substr(at + 1, row.find('\n', at + 1) - at - 1));
  std::vector<std::string> f;
  for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
  ASSERT_GT(f.size(), 9U);
  std::istringstream poses(read_bytes(host_sim_tunnel() + "/poses.txt"));
  std::string truth;
  for (int i = 0; i <= 11; ++i) std::getline(poses, truth);
  std::istringstream t(truth);
  double m[12];
  for (double& v : m) t >> v;
  EXPECT_GT(m[3], 2.0) << "the drone flew along the roadway";
  EXPECT_NEAR(std::stod(f[7]), m[3], 0.1);
  EXPECT_NEAR(std::stod(f[8]), m[7], 0.1);
  EXPECT_NEAR(std::stod(f[9]), m[11], 0.1);
}

TEST(Cli, SigtermStopsARunCleanlyWithAFinalStatus) {
  const std::string dir = scratch_dir("cli-sigterm");
  // host-sim replaying in a loop: only the signal ends it.
  std::string yaml = host_sim_yaml();
  replace_once(yaml, "loop: false", "loop: true");
  write_bytes(dir + "/endless.yaml", yaml);
  const CliResult r = run_cli({"run", "--board", dir + "/endless.yaml", "--json"}, 20000, 1500, dir);
  EXPECT_EQ(r.signal, 0) << "handled, not killed";
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"end\": \"signal\""), std::string::npos) << r.out;
  const std::string csv = read_bytes(dir + "/out/host-sim-poses.csv");
  ASSERT_FALSE(csv.empty());
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(last.find(",lost,"), std::string::npos) << "the last message says the stream ended: " << last;
}

TEST(Cli, WrongBoardFilesGiveOneLineNamingTheFile) {
  const std::string dir = scratch_dir("cli-bad-board");
  expect_one_line_error(run_cli({"run", "--board", dir + "/absent.yaml"}), dir + "/absent.yaml: no such board file");
  write_bytes(dir + "/typo.yaml", "board: x\narch: x86_64\nsorces: {}\n");
  expect_one_line_error(run_cli({"board", dir + "/typo.yaml"}), "typo.yaml: sources: missing");
  write_bytes(dir + "/garbled.yaml", "board: [x\n\t: :\n");
  expect_one_line_error(run_cli({"run", "--board", dir + "/garbled.yaml"}), "garbled.yaml: line");
}

TEST(Cli, AMissingReplayFolderIsAOneLineConfigureError) {
  const std::string dir = scratch_dir("cli-missing-replay");
  std::string yaml = read_bytes(board("host-sim"));
  replace_once(yaml, kHostSimPath, "path: no/such/scans");
  write_bytes(dir + "/board.yaml", yaml);
  expect_one_line_error(run_cli({"run", "--board", dir + "/board.yaml"}, 30000, -1, dir), "no/such/scans: no such file or folder");
}

TEST(Cli, ABoardForHardwareThisBinaryLacksSaysWhatIsMissing) {
  const std::string dir = scratch_dir("cli-not-built");
  std::string yaml = host_sim_yaml();
  replace_once(yaml, "backend: replay-kitti", "backend: libcamera");
  replace_once(yaml, "kind: lidar-odometry", "kind: binpick-pnp\n  binpick_pnp: {intrinsics: K.yaml}");
  write_bytes(dir + "/board.yaml", yaml);
  expect_one_line_error(run_cli({"run", "--board", dir + "/board.yaml"}, 30000, -1, dir), "backend 'libcamera' is not built into this binary");
}

TEST(Cli, ALidarThatCannotBindIsAOneLineConfigureError) {
  // The Orin board's VLP-16 listens on 192.168.2.10, an address this machine does not have.
  expect_one_line_error(run_cli({"run", "--board", board("jetson-orin-nano")}), "source 'lidar'");
}

// Truncated or garbled point-cloud files, each format: one line naming the file, exit 2.
struct BadCloud {
  const char* name;
  std::string bytes;
  const char* must_mention;
};

std::vector<BadCloud> bad_clouds() {
  const std::string pcd = read_bytes(shared_data("lidar_pair_outdoor/251370668.pcd"));
  const std::string ply = read_bytes(shared_data("rgbd_redwood/knot.ply"));
  const std::string ascii_pcd = read_bytes(shared_data("bunny/bun0.pcd"));
  std::string garbled_pcd = pcd;
  garbled_pcd.replace(garbled_pcd.find("FIELDS"), 6, "FIELZZ");
  std::string garbled_ascii = ascii_pcd;
  garbled_ascii.replace(garbled_ascii.find("0.0054215998"), 12, "0.00x4215998");
  std::string garbled_ply = ply;
  garbled_ply.replace(0, 3, "plx");
  return {
      {"truncated.pcd", pcd.substr(0, pcd.size() / 2), "data bytes follow"},
      {"garbled.pcd", garbled_pcd, "garbled.pcd"},
      {"garbled_ascii.pcd", garbled_ascii, "garbled_ascii.pcd"},
      {"truncated.ply", ply.substr(0, 3000), "truncated.ply"},
      {"garbled.ply", garbled_ply, "garbled.ply"},
      {"truncated.bin", std::string(16 * 100 + 7, '\0'), "truncated.bin"},
      {"empty.bin", "", "empty.bin"},
  };
}

TEST(Cli, CorruptPointCloudFilesGiveOneLineNamingTheFile) {
  const std::string dir = scratch_dir("cli-bad-clouds");
  for (const BadCloud& c : bad_clouds()) {
    const std::string path = dir + "/" + c.name;
    write_bytes(path, c.bytes);
    SCOPED_TRACE(c.name);
    const CliResult r = run_cli({"cloud-info", path});
    expect_one_line_error(r, path);
    EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << r.err;
  }
}

TEST(Cli, CloudInfoReadsRealFiles) {
  const CliResult r = run_cli({"cloud-info", shared_data("lidar_pair_outdoor/251371071.pcd"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"points_in_file\": "), std::string::npos);
  EXPECT_NE(r.out.find("\"intensity\": true"), std::string::npos);
}

}  // namespace
}  // namespace edgepose::test
