// SPDX-License-Identifier: Apache-2.0
// Board files: the shipped boards load; every kind of mistake gives one line naming the file
// and the field.
#include <gtest/gtest.h>

#include "board_file.hpp"
#include "test_files.hpp"

namespace edgepose::tools {
namespace {

using core::Errc;

std::string board_path(const std::string& name) { return std::string(EDGEPOSE_SOURCE_DIR) + "/boards/" + name + "/board.yaml"; }

TEST(BoardFile, ShippedBoardsAreValid) {
  for (const char* name : {"host-sim", "jetson-orin-nano", "jetson-xavier-nx"}) {
    auto b = load_board(board_path(name));
    ASSERT_TRUE(b) << b.error().message();
    EXPECT_EQ(b->name, name);
  }
}

TEST(BoardFile, HostSimReadsWhatItSays) {
  auto b = load_board(board_path("host-sim"));
  ASSERT_TRUE(b);
  EXPECT_EQ(b->arch, "x86_64");
  ASSERT_EQ(b->sources.size(), 1U);
  EXPECT_EQ(b->sources[0].backend, "replay-kitti");
  EXPECT_NE(b->sources[0].path.find("out/host-sim-tunnel/velodyne"), std::string::npos)
      << "resolved against the board file";
  EXPECT_EQ(b->estimator.kind, "lidar-odometry");
  EXPECT_DOUBLE_EQ(b->sources[0].rate_hz, 10.0);
  EXPECT_EQ(b->estimator.input, "lidar");
  EXPECT_EQ(b->outputs.at(0).kind, "pose-file");
  EXPECT_EQ(b->runner.max_frames, 0U) << "until the end of the data";
  EXPECT_EQ(b->backends.at("aravis"), BackendMode::off);
}

TEST(BoardFile, JetsonBoardsNameTheirToolchainAndRealDevices) {
  auto b = load_board(board_path("jetson-orin-nano"));
  ASSERT_TRUE(b);
  EXPECT_EQ(b->arch, "aarch64");
  EXPECT_EQ(b->toolchain, "aarch64-linux-gnu");
  EXPECT_EQ(b->backends.at("aravis"), BackendMode::on);
  EXPECT_EQ(b->sources[0].port, 2368);
  EXPECT_EQ(b->capacities.max_image_width, 3840U);
}

struct BadBoard {
  const char* name;
  const char* yaml;
  Errc code;
  const char* must_mention;
};

class BoardFileErrors : public ::testing::TestWithParam<BadBoard> {};

constexpr const char* kGood =
    "board: t\narch: x86_64\nsources:\n  lidar:\n    backend: replay-pcd\n    path: scans\n"
    "estimator:\n  kind: scan-centroid\n  input: lidar\noutputs:\n  - kind: pose-file\n    path: p.csv\n";

TEST_P(BoardFileErrors, OneLineNamingFileAndField) {
  const std::string path = test::scratch_dir(std::string("board-") + GetParam().name) + "/board.yaml";
  test::write_bytes(path, GetParam().yaml);
  auto b = load_board(path);
  ASSERT_FALSE(b) << "accepted:\n" << GetParam().yaml;
  EXPECT_EQ(b.error().code, GetParam().code);
  const std::string_view msg = b.error().message();
  EXPECT_EQ(msg.find('\n'), std::string_view::npos) << "one line";
  EXPECT_EQ(msg.rfind(path, 0), 0U) << "starts with the file: " << msg;
  EXPECT_NE(msg.find(GetParam().must_mention), std::string_view::npos) << msg;
}

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGood;
  s.replace(s.find(from), from.size(), to);
  return s;
}

const std::string kNotYaml = "board: [unclosed\n";
const std::string kMissingArch = with("arch: x86_64\n", "");
const std::string kBadArch = with("arch: x86_64", "arch: sparc");
const std::string kBadRate = with("    path: scans\n", "    path: scans\n    rate_hz: fast\n");
const std::string kNegativeRate = with("    path: scans\n", "    path: scans\n    rate_hz: -1\n");
const std::string kUnknownField = with("    path: scans\n", "    path: scans\n    rate_hz: 10\n    lopo: true\n");
const std::string kUnknownBackend = with("backend: replay-pcd", "backend: kinect9");
const std::string kMissingPath = with("    path: scans\n", "");
const std::string kWrongInput = with("input: lidar", "input: camera");
const std::string kBadCapacity = std::string(kGood) + "capacities:\n  buffers: 1000\n";
const std::string kBadMode = std::string(kGood) + "backends:\n  aravis: maybe\n";
const std::string kUnknownLibrary = std::string(kGood) + "backends:\n  cuda: on\n";
const std::string kSinkAsSource = with("backend: replay-pcd", "backend: pose-file");
const std::string kNoOutputs = with("outputs:\n  - kind: pose-file\n    path: p.csv\n", "outputs: []\n");
const std::string kAarch64NoToolchain = with("arch: x86_64", "arch: aarch64");
const std::string kBadPort = with("    path: scans\n", "    path: scans\n    port: 70000\n");
const std::string kCell = "  - kind: modbus-tcp\n    port: 1502\n";
const std::string kBadWordOrder = std::string(kGood) + kCell + "    register_map: {word_order: ABCD}\n";
const std::string kFloatDecimals = std::string(kGood) + kCell + "    register_map: {position_decimals: 2}\n";
const std::string kBadHandshake = std::string(kGood) + kCell + "    handshake: {mode: polled}\n";
const std::string kRtuNoDevice = std::string(kGood) + "  - kind: modbus-rtu\n    baud: 19200\n";
const std::string kCanNoInterface = std::string(kGood) + "  - kind: socketcan\n";
const std::string kCanBadNode = std::string(kGood) + "  - kind: can-udp\n    port: 9000\n    can: {node_id: 200}\n";
const std::string kMavlinkBadMessage = std::string(kGood) + "  - kind: mavlink-udp\n    mavlink: {message: attitude}\n";
const std::string kWatchdogTooShort = std::string(kGood) + "runner:\n  acquire_timeout_ms: 500\n  watchdog_ms: 400\n";

INSTANTIATE_TEST_SUITE_P(
    Mistakes, BoardFileErrors,
    ::testing::Values(BadBoard{"not_yaml", kNotYaml.c_str(), Errc::corrupt_data, "not valid YAML"},
                      BadBoard{"missing_arch", kMissingArch.c_str(), Errc::invalid_config, "arch: missing"},
                      BadBoard{"bad_arch", kBadArch.c_str(), Errc::invalid_config, "arch: expected one of aarch64|x86_64, got 'sparc'"},
                      BadBoard{"bad_rate", kBadRate.c_str(), Errc::invalid_config, "sources.lidar.rate_hz: expected a number"},
                      BadBoard{"negative_rate", kNegativeRate.c_str(), Errc::invalid_config, "got '-1'"},
                      BadBoard{"unknown_field", kUnknownField.c_str(), Errc::invalid_config, "sources.lidar.lopo: unknown field"},
                      BadBoard{"unknown_backend", kUnknownBackend.c_str(), Errc::invalid_config, "unknown source backend 'kinect9'"},
                      BadBoard{"missing_path", kMissingPath.c_str(), Errc::invalid_config, "sources.lidar.path: missing"},
                      BadBoard{"wrong_input", kWrongInput.c_str(), Errc::invalid_config, "no source named 'camera'"},
                      BadBoard{"bad_capacity", kBadCapacity.c_str(), Errc::invalid_config, "capacities.buffers"},
                      BadBoard{"bad_mode", kBadMode.c_str(), Errc::invalid_config, "backends.aravis: expected on, off or auto"},
                      BadBoard{"unknown_library", kUnknownLibrary.c_str(), Errc::invalid_config, "backends.cuda: unknown library"},
                      BadBoard{"sink_as_source", kSinkAsSource.c_str(), Errc::invalid_config, "unknown source backend 'pose-file'"},
                      BadBoard{"no_outputs", kNoOutputs.c_str(), Errc::invalid_config, "outputs: expected a non-empty list"},
                      BadBoard{"aarch64_no_toolchain", kAarch64NoToolchain.c_str(), Errc::invalid_config, "toolchain: missing"},
                      BadBoard{"bad_port", kBadPort.c_str(), Errc::invalid_config, "sources.lidar.port"},
                      BadBoard{"bad_word_order", kBadWordOrder.c_str(), Errc::invalid_config,
                               "outputs[1].register_map.word_order: expected one of abcd|badc|cdab|dcba, got 'ABCD'"},
                      BadBoard{"float_decimals", kFloatDecimals.c_str(), Errc::invalid_config, "decimals apply to int32/int16 only"},
                      BadBoard{"bad_handshake", kBadHandshake.c_str(), Errc::invalid_config, "outputs[1].handshake.mode"},
                      BadBoard{"rtu_no_device", kRtuNoDevice.c_str(), Errc::invalid_config, "outputs[1].device: missing"},
                      BadBoard{"can_no_interface", kCanNoInterface.c_str(), Errc::invalid_config, "outputs[1].interface: missing"},
                      BadBoard{"can_bad_node", kCanBadNode.c_str(), Errc::invalid_config, "outputs[1].can.node_id"},
                      BadBoard{"mavlink_bad_message", kMavlinkBadMessage.c_str(), Errc::invalid_config, "outputs[1].mavlink.message"},
                      BadBoard{"watchdog_too_short", kWatchdogTooShort.c_str(), Errc::invalid_config,
                               "runner.watchdog_ms: must exceed runner.acquire_timeout_ms"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(BoardFile, CellOutputsReadEveryField) {
  const std::string path = test::scratch_dir("board-cell") + "/board.yaml";
  test::write_bytes(path, std::string(kGood) +
                              "  - kind: modbus-tcp\n    address: 127.0.0.1\n    port: 0\n    unit_id: 7\n"
                              "    register_map: {rotation: intrinsic_zyz, length_unit: m, angle_unit: rad, number_format: int16,"
                              " word_order: dcba, position_decimals: 3, rotation_decimals: 4, base_address: 100}\n"
                              "    handshake: {mode: triggered, trigger_timeout_ms: 900, max_pose_age_ms: 250, peer_heartbeat_timeout_ms: 3000}\n"
                              "  - kind: mavlink-serial\n    device: /dev/ttyTHS1\n    mavlink: {message: vision_position_estimate}\n");
  auto b = load_board(path);
  ASSERT_TRUE(b) << b.error().message();
  const OutputSpec& m = b->outputs.at(1);
  EXPECT_EQ(m.port, 0);
  EXPECT_EQ(m.unit_id, 7);
  EXPECT_EQ(m.modbus.map.pose.rotation, core::RotationConvention::intrinsic_zyz);
  EXPECT_EQ(m.modbus.map.pose.length, codec::LengthUnit::m);
  EXPECT_EQ(m.modbus.map.format, codec::NumberFormat::int16);
  EXPECT_EQ(m.modbus.map.word_order, codec::WordOrder::dcba);
  EXPECT_EQ(m.modbus.map.rotation_decimals, 4);
  EXPECT_EQ(m.modbus.map.base_address, 100);
  EXPECT_TRUE(m.modbus.triggered);
  EXPECT_EQ(m.modbus.trigger_timeout_ms, 900);
  EXPECT_EQ(m.modbus.max_pose_age_ms, 250);
  const OutputSpec& v = b->outputs.at(2);
  EXPECT_EQ(v.baud, 921600) << "MAVLink serial default";
  EXPECT_FALSE(v.mavlink.odometry);
}

TEST(BoardFile, ModbusDefaultsToItsRegisteredPort) {
  const std::string path = test::scratch_dir("board-cell-default") + "/board.yaml";
  test::write_bytes(path, std::string(kGood) + "  - kind: modbus-tcp\n");
  auto b = load_board(path);
  ASSERT_TRUE(b) << b.error().message();
  EXPECT_EQ(b->outputs.at(1).port, 502);
  EXPECT_EQ(b->outputs.at(1).modbus.map.format, codec::NumberFormat::float32);
  EXPECT_FALSE(b->outputs.at(1).modbus.triggered);
}

TEST(BoardFile, AMissingFileIsNotFound) {
  auto b = load_board("/nonexistent/board.yaml");
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, Errc::not_found);
  EXPECT_NE(b.error().message().find("/nonexistent/board.yaml"), std::string_view::npos);
}

}  // namespace
}  // namespace edgepose::tools
