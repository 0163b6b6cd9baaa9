// SPDX-License-Identifier: Apache-2.0
// A robot cell end to end: `edgepose run` estimates lidar odometry on a simulated tunnel and
// serves the poses on Modbus; real peers (pymodbus, mbpoll) read them and drive the trigger
// handshake, over TCP, over RTU on a pty pair, and in client mode (edgepose writes into a
// pymodbus PLC). Every value a peer decoded is compared with what the estimator produced,
// taken from the pose-file output of the same run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_process.hpp"
#include "edgepose/codec/modbus_register_map.hpp"
#include "modbus_test_peer.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

using codec::NumberFormat;
using codec::WordOrder;
using core::RotationConvention;
using modbus::CommandResult;
using modbus::run_command;

const std::string kPeer = std::string(EDGEPOSE_SOURCE_DIR) + "/tests/integration/peers/cell_peer_pymodbus.py";

// One row of the pose-file CSV.
struct EstimatedPose {
  std::int64_t latency_ns = 0;
  std::string status;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

std::vector<EstimatedPose> read_csv(const std::string& path) {
  std::vector<EstimatedPose> rows;
  std::istringstream in(read_bytes(path));
  std::string line;
  std::getline(in, line);  // header: sequence,t_capture_ns,latency_ns,status,quality,parent,child,x_m,...,qw,qx,qy,qz,...
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 14) continue;
    EstimatedPose p;
    p.latency_ns = std::stoll(f[2]);
    p.status = f[3];
    p.T.translation() = Eigen::Vector3d(std::stod(f[7]), std::stod(f[8]), std::stod(f[9]));
    p.T.linear() = Eigen::Quaterniond(std::stod(f[10]), std::stod(f[11]), std::stod(f[12]), std::stod(f[13])).toRotationMatrix();
    rows.push_back(p);
  }
  return rows;
}

#ifdef EDGEPOSE_CELL_TEST_UNDER_EMULATION
// Under qemu-user the odometry takes about a second a sweep and the simulator a second to
// write one: the cell, not the estimator, is under test here, so the emulated build uses the
// placeholder estimator on a shorter flight (3 s at 20 Hz).
constexpr const char* kEstimator = "scan-centroid";
constexpr const char* kSweeps = "60";
constexpr int kTriggerTimeoutMs = 20000;
#else
constexpr const char* kEstimator = "lidar-odometry";
constexpr const char* kSweeps = "120";
constexpr int kTriggerTimeoutMs = 2000;
#endif

// A simulated tunnel flight shared by every case and every test process (the odometry rotates,
// so each rotation convention gets values worth checking). Written once into the build tree:
// a process that finds it missing writes a private copy and renames it into place.
const std::string& tunnel_sequence() {
  static const std::string dir = [] {
    const std::string d = std::string(EDGEPOSE_CELL_TEST_CACHE) + "/robot-cell-seq";
    if (!std::filesystem::exists(d)) {
      const std::string tmp = d + ".tmp" + std::to_string(getpid());
      const CliResult sim = run_cli({"tunnel-sim", "--preset", "features", "--sweeps", kSweeps, "--out", tmp}, 300000);
      EXPECT_EQ(sim.exit_code, 0) << sim.err;
      std::error_code ec;
      std::filesystem::rename(tmp, d, ec);  // another process may have won: its copy is the same
      std::filesystem::remove_all(tmp, ec);
    }
    return d + "/velodyne";
  }();
  return dir;
}

struct CellCase {
  const char* name;
  RotationConvention rotation;
  const char* length_unit;
  const char* angle_unit;
  NumberFormat format;
  WordOrder order;
  int position_decimals;
  int rotation_decimals;
  bool triggered;
};

codec::RegisterMapConfig map_of(const CellCase& c) {
  codec::RegisterMapConfig m;
  m.pose = {c.rotation, *codec::parse_length_unit(c.length_unit), *codec::parse_angle_unit(c.angle_unit)};
  m.format = c.format;
  m.word_order = c.order;
  m.position_decimals = static_cast<std::uint8_t>(c.position_decimals);
  m.rotation_decimals = static_cast<std::uint8_t>(c.rotation_decimals);
  return m;
}

std::string board_yaml(const CellCase& c, const std::string& output_lines) {
  std::ostringstream y;
  y << "board: cell-test\narch: x86_64\n"
    << "sources:\n  lidar:\n    backend: replay-kitti\n    path: " << tunnel_sequence() << "\n    rate_hz: 20\n"
    << "estimator:\n  kind: " << kEstimator << "\n  input: lidar\n"
    << "outputs:\n  - kind: pose-file\n    path: poses.csv\n    format: csv\n"
    << output_lines
    << "    register_map: {rotation: " << core::to_string(c.rotation) << ", length_unit: " << c.length_unit
    << ", angle_unit: " << c.angle_unit << ", number_format: " << codec::to_string(c.format)
    << ", word_order: " << codec::to_string(c.order) << ", position_decimals: " << c.position_decimals
    << ", rotation_decimals: " << c.rotation_decimals << "}\n"
    << "    handshake: {mode: " << (c.triggered ? "triggered" : "continuous")
    << ", max_pose_age_ms: 2000, trigger_timeout_ms: " << kTriggerTimeoutMs << "}\n"
    << "runner:\n  status_period_ms: 1000\n  acquire_timeout_ms: 1000\n";
  return y.str();
}

// Every result the peer decoded is one the estimator produced (matched by latency, which the
// runner writes identically to every output), in the configured units and convention.
void expect_peer_saw_the_estimates(const std::string& results_path, const std::string& csv_path, const CellCase& c,
                                   std::size_t expected_results) {
  const std::vector<EstimatedPose> estimates = read_csv(csv_path);
  ASSERT_FALSE(estimates.empty());
  const codec::RegisterMapConfig map = map_of(c);
  std::ifstream in(results_path);
  std::size_t checked = 0;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    ASSERT_EQ(r["status"].get<int>(), 0) << line;
    const auto latency_us = r["latency_us"].get<std::int64_t>();
    const auto values = r["values"].get<std::vector<double>>();
    // Latencies repeat at 1 us resolution (the placeholder estimator takes about as long each
    // frame): the result must equal one of the estimates with its latency.
    auto equals = [&](const EstimatedPose& e) {
      const codec::PoseFields want = codec::to_fields(e.T, map.pose);
      if (values.size() != want.count) return false;
      for (std::size_t i = 0; i < want.count; ++i) {
        const int decimals = i < 3 ? c.position_decimals : c.rotation_decimals;
        const double tol = c.format == NumberFormat::float32 ? 1e-5 * std::max(1.0, std::abs(want.values[i]))
                                                             : 0.51 * std::pow(10.0, -decimals);
        if (std::abs(values[i] - want.values[i]) > tol) return false;
      }
      return true;
    };
    std::size_t candidates = 0;
    bool matched = false;
    for (const EstimatedPose& e : estimates) {
      if (e.latency_ns / 1000 != latency_us || (e.status != "ok" && e.status != "degenerate")) continue;
      ++candidates;
      matched = matched || equals(e);
    }
    ASSERT_GT(candidates, 0u) << "no estimate with latency " << latency_us << " us: " << line;
    EXPECT_TRUE(matched) << c.name << ": none of the " << candidates << " estimates with latency " << latency_us
                         << " us has these values: " << line;
    ++checked;
  }
  EXPECT_EQ(checked, expected_results);
}

// `edgepose run --board B` on a thread; finish() (or the destructor) sends SIGTERM and waits.
class RunningBoard {
 public:
  RunningBoard(const std::string& board, const std::string& cwd)
      : thread_([this, board, cwd] { result_ = run_cli_until({"run", "--board", board}, done_, 60000, cwd); }) {}
  ~RunningBoard() { finish(); }
  const CliResult& finish() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
    return result_;
  }

 private:
  std::atomic<bool> done_{false};
  CliResult result_;
  std::thread thread_;
};

std::string peer_command(const std::string& transport, const CellCase& c, const std::string& out) {
  return "/usr/bin/python3 " + kPeer + " " + transport + " --order " + std::string(codec::to_string(c.order)) +
         " --mode " + (c.triggered ? "triggered" : "continuous") + " --results 5 --out " + out + " 2>&1";
}

class ModbusTcpCell : public ::testing::TestWithParam<CellCase> {};

TEST_P(ModbusTcpCell, PymodbusReadsTheEstimatesAndDrivesTheHandshake) {
  const CellCase& c = GetParam();
  const std::string dir = scratch_dir(std::string("robot-cell-tcp-") + c.name);
  const std::uint16_t port = modbus::free_tcp_port();
  write_bytes(dir + "/board.yaml",
              board_yaml(c, "  - kind: modbus-tcp\n    address: 127.0.0.1\n    port: " + std::to_string(port) + "\n"));
  RunningBoard cell(dir + "/board.yaml", dir);
  ASSERT_TRUE(modbus::wait_for_listener(port)) << "edgepose run never listened: " << cell.finish().err;
  const CommandResult peer = run_command(peer_command("--port " + std::to_string(port), c, dir + "/results.jsonl"), 40);
  const CliResult& run = cell.finish();
  ASSERT_EQ(peer.status, 0) << peer.output;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_peer_saw_the_estimates(dir + "/results.jsonl", dir + "/poses.csv", c, 5);
}

INSTANTIATE_TEST_SUITE_P(
    Encodings, ModbusTcpCell,
    ::testing::Values(
        CellCase{"quat_f32_abcd", RotationConvention::quaternion_wxyz, "mm", "deg", NumberFormat::float32, WordOrder::abcd, 0, 0, false},
        CellCase{"zyx_f32_cdab_trig", RotationConvention::intrinsic_zyx, "mm", "deg", NumberFormat::float32, WordOrder::cdab, 0, 0, true},
        CellCase{"xyz_f32_badc", RotationConvention::fixed_xyz, "m", "rad", NumberFormat::float32, WordOrder::badc, 0, 0, false},
        CellCase{"rvec_f32_dcba_trig", RotationConvention::rotation_vector, "mm", "deg", NumberFormat::float32, WordOrder::dcba, 0, 0, true},
        CellCase{"zyz_i32_cdab", RotationConvention::intrinsic_zyz, "mm", "deg", NumberFormat::int32, WordOrder::cdab, 3, 4, false},
        CellCase{"zyx_i16_abcd_trig", RotationConvention::intrinsic_zyx, "mm", "deg", NumberFormat::int16, WordOrder::abcd, 0, 2, true}),
    [](const ::testing::TestParamInfo<CellCase>& p) { return std::string(p.param.name); });

const CellCase kDefault{"default", RotationConvention::quaternion_wxyz, "mm", "deg", NumberFormat::float32, WordOrder::abcd, 0, 0, false};

// mbpoll prints "[39]: \t123.456" per value; x, y, z of the pose start at register 39 (1-based).
std::vector<double> mbpoll_floats(const std::string& output) {
  std::vector<double> v;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find("]:");
    if (line.rfind('[', 0) == 0 && colon != std::string::npos) v.push_back(std::stod(line.substr(colon + 2)));
  }
  return v;
}

TEST(ModbusTcpCellMbpoll, ReadsThePoseInBothFloatWordOrders) {
  for (const WordOrder order : {WordOrder::abcd, WordOrder::cdab}) {
    CellCase c = kDefault;
    c.order = order;
    const std::string dir = scratch_dir(std::string("robot-cell-mbpoll-") + std::string(codec::to_string(order)));
    const std::uint16_t port = modbus::free_tcp_port();
    write_bytes(dir + "/board.yaml",
                board_yaml(c, "  - kind: modbus-tcp\n    address: 127.0.0.1\n    port: " + std::to_string(port) + "\n"));
    RunningBoard cell(dir + "/board.yaml", dir);
    ASSERT_TRUE(modbus::wait_for_listener(port)) << "edgepose run never listened: " << cell.finish().err;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a few estimates in
    const std::string big_endian = order == WordOrder::abcd ? " -B" : "";  // PLATFORM.md: -B is abcd, default cdab
    const CommandResult poll = run_command("mbpoll -m tcp -a 1 -p " + std::to_string(port) + " -t 4:float" + big_endian +
                                           " -r 39 -c 3 -1 127.0.0.1 2>&1");
    cell.finish();
    ASSERT_EQ(poll.status, 0) << poll.output;
    const std::vector<double> xyz = mbpoll_floats(poll.output);
    ASSERT_EQ(xyz.size(), 3u) << poll.output;
    // The pose read must be one of the estimates (they differ by ~0.2 m per sweep).
    bool found = false;
    for (const EstimatedPose& e : read_csv(dir + "/poses.csv")) {
      const Eigen::Vector3d mm = e.T.translation() * 1000.0;
      found = found || (std::abs(mm.x() - xyz[0]) < 0.01 && std::abs(mm.y() - xyz[1]) < 0.01 && std::abs(mm.z() - xyz[2]) < 0.01);
    }
    EXPECT_TRUE(found) << codec::to_string(order) << ": " << poll.output;
  }
}

TEST(ModbusRtuCell, PymodbusDrivesTheHandshakeOverAPtyPair) {
  CellCase c = kDefault;
  c.triggered = true;
  c.rotation = RotationConvention::intrinsic_zyx;
  const std::string dir = scratch_dir("robot-cell-rtu");
  modbus::PtyPair pty;
  write_bytes(dir + "/board.yaml", board_yaml(c, "  - kind: modbus-rtu\n    device: " + pty.server_end() +
                                                     "\n    baud: 115200\n    parity: even\n    unit_id: 1\n"));
  RunningBoard cell(dir + "/board.yaml", dir);
  const CommandResult peer =
      run_command(peer_command("--serial " + pty.peer_end() + " --baud 115200", c, dir + "/results.jsonl"), 40);
  const CliResult& run = cell.finish();
  ASSERT_EQ(peer.status, 0) << peer.output;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_peer_saw_the_estimates(dir + "/results.jsonl", dir + "/poses.csv", c, 5);
}

TEST(ModbusClientCell, EdgeposeWritesTheMapIntoAPlc) {
  const CellCase c = kDefault;
  const std::string dir = scratch_dir("robot-cell-client");
  const std::uint16_t port = modbus::free_tcp_port();
  modbus::Process plc({"/usr/bin/python3", std::string(EDGEPOSE_SOURCE_DIR) + "/tests/integration/peers/modbus_plc_server.py",
                       std::to_string(port), "200"});
  ASSERT_TRUE(modbus::wait_for_listener(port)) << "the pymodbus PLC did not start";
  write_bytes(dir + "/board.yaml", board_yaml(c, "  - kind: modbus-client\n    address: 127.0.0.1\n    port: " +
                                                     std::to_string(port) + "\n"));
  RunningBoard cell(dir + "/board.yaml", dir);
  // The peer reads the PLC's registers, where edgepose keeps the map.
  const CommandResult peer =
      run_command(peer_command("--plc --port " + std::to_string(port), c, dir + "/results.jsonl"), 40);
  const CliResult& run = cell.finish();
  ASSERT_EQ(peer.status, 0) << peer.output;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_peer_saw_the_estimates(dir + "/results.jsonl", dir + "/poses.csv", c, 5);
}

// CAN-over-UDP and MAVLink outputs of the same kind of run, decoded by `edgepose bus-monitor`:
// every pose a monitor decoded is an estimate of the run (CAN: 0.1 mm steps; MAVLink: FRD).
std::vector<nlohmann::json> json_items(const std::string& out, const std::string& type) {
  std::vector<nlohmann::json> items;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    nlohmann::json j = nlohmann::json::parse(line);
    if (j.value("type", "") == type) items.push_back(j);
  }
  return items;
}

bool matches_an_estimate(const std::vector<EstimatedPose>& estimates, const Eigen::Vector3d& p, double tol) {
  for (const EstimatedPose& e : estimates) {
    if ((e.T.translation() - p).cwiseAbs().maxCoeff() < tol) return true;
  }
  return false;
}

TEST(CanAndMavlinkCell, BusMonitorDecodesWhatTheRunPublished) {
  const std::string dir = scratch_dir("robot-cell-can-mavlink");
  const std::uint16_t can_port = modbus::free_udp_port();
  const std::uint16_t mav_port = modbus::free_udp_port();
  std::string yaml = board_yaml(kDefault, "  - kind: modbus-tcp\n    port: 0\n");
  yaml.replace(yaml.find("runner:"), 7,
               "  - kind: can-udp\n    address: 127.0.0.1\n    port: " + std::to_string(can_port) +
                   "\n    can: {node_id: 3, heartbeat_period_ms: 200}\n  - kind: mavlink-udp\n    address: 127.0.0.1\n"
                   "    port: " + std::to_string(mav_port) + "\nrunner:");
  write_bytes(dir + "/board.yaml", yaml);
  CliResult can_out;
  CliResult mav_out;
  std::thread can_monitor([&] {
    can_out = run_cli({"bus-monitor", "can", "--udp-port", std::to_string(can_port), "--node", "3", "--count", "12",
                       "--timeout-ms", "20000", "--json"}, 40000);
  });
  std::thread mav_monitor([&] {
    mav_out = run_cli({"bus-monitor", "mavlink", "--udp-port", std::to_string(mav_port), "--count", "12",
                       "--timeout-ms", "20000", "--json"}, 40000);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both monitors bound
  {
    RunningBoard cell(dir + "/board.yaml", dir);
    can_monitor.join();
    mav_monitor.join();
  }
  ASSERT_EQ(can_out.exit_code, 0) << can_out.err;
  ASSERT_EQ(mav_out.exit_code, 0) << mav_out.err;
  const std::vector<EstimatedPose> estimates = read_csv(dir + "/poses.csv");

  const auto can_poses = json_items(can_out.out, "can_pose");
  ASSERT_FALSE(can_poses.empty()) << can_out.out;
  for (const nlohmann::json& p : can_poses) {
    if (p["status"] != "ok" && p["status"] != "degenerate") continue;
    const auto xyz = p["position_m"].get<std::vector<double>>();
    EXPECT_TRUE(matches_an_estimate(estimates, {xyz[0], xyz[1], xyz[2]}, 0.6e-4)) << p.dump();
    EXPECT_EQ(p["torn_sets"].get<int>(), 0);
  }
  EXPECT_FALSE(json_items(can_out.out, "can_heartbeat").empty()) << can_out.out;

  std::size_t odometry = 0;
  for (const nlohmann::json& m : json_items(mav_out.out, "odometry")) {
    const auto xyz = m["position"].get<std::vector<double>>();
    EXPECT_TRUE(matches_an_estimate(estimates, {xyz[0], -xyz[1], -xyz[2]}, 1e-4)) << "FRD back to FLU: " << m.dump();
    ++odometry;
  }
  EXPECT_GT(odometry, 0u) << mav_out.out;
  EXPECT_FALSE(json_items(mav_out.out, "heartbeat").empty()) << mav_out.out;
}

}  // namespace
}  // namespace edgepose::test
