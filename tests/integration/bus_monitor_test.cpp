// SPDX-License-Identifier: Apache-2.0
// `edgepose bus-monitor` end to end: a real peer in this process (ModbusTcpServer, CanPoseSink
// on UdpCanBus, MavlinkUdpPoseSink) sends known poses, the CLI runs as a child and its JSON lines
// must show those poses; garbage on the wire is counted, never fatal; usage errors are one line.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <future>
#include <numbers>
#include <sstream>
#include <thread>

#include "cli_process.hpp"
#include "modbus_test_peer.hpp"
#include "edgepose/codec/can_pose_codec.hpp"
#include "edgepose/codec/mavlink_frame.hpp"
#include "edgepose/codec/modbus_register_map.hpp"
#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "edgepose/hal/socketcan/can_pose_sink.hpp"
#include "edgepose/hal/socketcan/udp_can_bus.hpp"

namespace edgepose::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
#if EDGEPOSE_HAVE_LIBMODBUS  // the monitor's Modbus side is ModbusTcpClient (libmodbus)
constexpr bool kHaveLibmodbus = true;
#else
constexpr bool kHaveLibmodbus = false;
#endif
#define SKIP_WITHOUT_LIBMODBUS() \
  if (!kHaveLibmodbus) GTEST_SKIP() << "built without libmodbus: see BusMonitorModbus.NotBuiltIsOneLine"

/// The JSON lines of stdout, parsed (JSON objects are YAML flow mappings).
std::vector<YAML::Node> json_lines(const std::string& out) {
  std::vector<YAML::Node> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(YAML::Load(line));
  }
  return lines;
}

void expect_one_line_failure(const CliResult& r, int code, const std::string& must_mention) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.signal, 0) << "no crash";
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(must_mention), std::string::npos) << r.err;
}

using modbus::free_udp_port;

/// A connected UDP socket to 127.0.0.1:port, for probes and garbage.
class UdpSender {
 public:
  explicit UdpSender(std::uint16_t port) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  ~UdpSender() { close(fd_); }
  void send(const std::vector<std::uint8_t>& bytes) { ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size())); }

  /// Sends a 1-byte probe until one is not refused (ICMP port unreachable comes back at once on
  /// loopback): then the monitor is bound and has received exactly that probe. False after 5 s.
  bool wait_until_bound(std::uint8_t probe_byte) {
    for (int i = 0; i < 250; ++i) {
      std::uint8_t b = probe_byte;
      if (::send(fd_, &b, 1, 0) == 1) {
        pollfd p{fd_, POLLIN, 0};
        poll(&p, 1, 20);
        std::uint8_t sink = 0;
        if (recv(fd_, &sink, 1, MSG_DONTWAIT) < 0 && errno != ECONNREFUSED) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  int fd_;
};

Eigen::Matrix3d rz_ry_rx(double z, double y, double x) {
  return (Eigen::AngleAxisd(z, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(y, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(x, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// ---------------------------------------------------------------------------------- Modbus

class ModbusPeer {
 public:
  ModbusPeer(const codec::RegisterMapConfig& config, std::span<const std::uint16_t> map) {
    hal::modbus::ModbusTcpServer::Config c;
    c.port = 0;
    c.register_count = static_cast<std::uint16_t>(config.base_address + map.size());
    server_ = std::make_unique<hal::modbus::ModbusTcpServer>(c);
    EXPECT_TRUE(server_->configure());
    EXPECT_TRUE(server_->start());
    EXPECT_TRUE(server_->write_registers(config.base_address, map));
    thread_ = std::thread([this] {
      while (!stop_.load()) (void)server_->poll(10'000'000);
    });
  }
  ~ModbusPeer() {
    stop_.store(true);
    thread_.join();
    (void)server_->stop();
  }
  std::string port() const { return std::to_string(server_->bound_port()); }

 private:
  std::unique_ptr<hal::modbus::ModbusTcpServer> server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// int32, word order cdab, 3 decimals, KUKA A/B/C in degrees, at base 100: nothing default.
codec::RegisterMapConfig kuka_int32_cdab() {
  codec::RegisterMapConfig c;
  c.pose = {core::RotationConvention::intrinsic_zyx, codec::LengthUnit::mm, codec::AngleUnit::deg};
  c.format = codec::NumberFormat::int32;
  c.word_order = codec::WordOrder::cdab;
  c.position_decimals = 3;
  c.rotation_decimals = 3;
  c.base_address = 100;
  return c;
}

codec::CellOutput known_output() {
  codec::CellOutput out;
  out.firmware_version = 0x0102;
  out.heartbeat_out = 5;
  out.state = codec::reg::kStReady | codec::reg::kStResultReady | codec::reg::kStPoseValid | codec::reg::kStContinuous;
  out.status = codec::CellStatus::ok;
  out.sequence = 70000;  // above 16 bits: the word order matters
  out.acquisition_id = 17;
  out.object_count = 1;
  out.quality = 0.8125F;
  out.capture_time_ms = 123456789;
  out.latency_us = 2345;
  out.health = {71, 2, 3, 4, 5, 6, 9, 1};
  out.pose.values = {500.123, -1250.5, 2000.001, 90.0, -30.25, 12.345, 0};
  out.pose.count = 6;
  return out;
}

TEST(BusMonitorModbus, DecodesANonDefaultEncodingFromTheMapAlone) {
  SKIP_WITHOUT_LIBMODBUS();
  const codec::RegisterMapConfig config = kuka_int32_cdab();
  std::vector<std::uint16_t> map(codec::register_count(config));
  ASSERT_TRUE(codec::encode_output(known_output(), config, map));
  // Hand-derived (docs/register-map.md): 70000 = 0x00011170, cdab puts the low word first;
  // x = 500.123 mm x 10^3 = 500123 = 0x0007A19B.
  ASSERT_EQ(map[12], 0x1170);
  ASSERT_EQ(map[13], 0x0001);
  ASSERT_EQ(map[38], 0xA19B);
  ASSERT_EQ(map[39], 0x0007);
  ModbusPeer peer(config, map);

  const CliResult r = run_cli({"bus-monitor", "modbus", "--address", "127.0.0.1", "--port", peer.port(), "--base", "100",
                               "--count", "2", "--period-ms", "20", "--json"},
                              10000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 3U) << r.out;
  for (int i = 0; i < 2; ++i) {
    const YAML::Node& j = lines[i];
    EXPECT_EQ(j["type"].as<std::string>(), "modbus");
    EXPECT_EQ(j["seq"].as<std::uint32_t>(), 70000U);
    EXPECT_EQ(j["status"].as<std::string>(), "ok");
    EXPECT_EQ(j["state"].as<std::vector<std::string>>(),
              (std::vector<std::string>{"READY", "RESULT_READY", "POSE_VALID", "CONTINUOUS"}));
    EXPECT_TRUE(j["pose_valid"].as<bool>());
    EXPECT_EQ(j["acquisition_id"].as<int>(), 17);
    EXPECT_DOUBLE_EQ(j["quality"].as<double>(), 0.8125);
    EXPECT_EQ(j["latency_us"].as<int>(), 2345);
    EXPECT_EQ(j["capture_time_ms"].as<std::uint32_t>(), 123456789U);
    EXPECT_EQ(j["firmware"].as<std::string>(), "1.2");
    EXPECT_EQ(j["rotation_convention"].as<std::string>(), "intrinsic_zyx");
    EXPECT_EQ(j["length_unit"].as<std::string>(), "mm");
    EXPECT_EQ(j["angle_unit"].as<std::string>(), "deg");
    EXPECT_EQ(j["number_format"].as<std::string>(), "int32");
    EXPECT_EQ(j["word_order"].as<std::string>(), "cdab");
    EXPECT_EQ(j["position_decimals"].as<int>(), 3);
    const auto p = j["position"].as<std::vector<double>>();
    const auto rot = j["rotation"].as<std::vector<double>>();
    ASSERT_EQ(p.size(), 3U);
    ASSERT_EQ(rot.size(), 3U);
    EXPECT_NEAR(p[0], 500.123, 1e-9);
    EXPECT_NEAR(p[1], -1250.5, 1e-9);
    EXPECT_NEAR(p[2], 2000.001, 1e-9);
    EXPECT_NEAR(rot[0], 90.0, 1e-9);
    EXPECT_NEAR(rot[1], -30.25, 1e-9);
    EXPECT_NEAR(rot[2], 12.345, 1e-9);
    EXPECT_EQ(j["health"]["frames"].as<int>(), 71);
    EXPECT_EQ(j["health"]["source_timeouts"].as<int>(), 2);
    EXPECT_EQ(j["health"]["requests"].as<int>(), 9);
    EXPECT_EQ(j["health"]["rejected"].as<int>(), 1);
  }
  EXPECT_EQ(lines[2]["type"].as<std::string>(), "summary");
  EXPECT_EQ(lines[2]["reads"].as<int>(), 3) << "the identity block, then one read per line";
}

TEST(BusMonitorModbus, TextLineNamesUnitsAndConvention) {
  SKIP_WITHOUT_LIBMODBUS();
  const codec::RegisterMapConfig config = kuka_int32_cdab();
  std::vector<std::uint16_t> map(codec::register_count(config));
  ASSERT_TRUE(codec::encode_output(known_output(), config, map));
  ModbusPeer peer(config, map);
  const CliResult r = run_cli({"bus-monitor", "modbus", "--address", "127.0.0.1", "--port", peer.port(), "--base", "100",
                               "--count", "1"},
                              10000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seq 70000 ok [READY RESULT_READY POSE_VALID CONTINUOUS]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("xyz 500.123 -1250.5 2000 mm | intrinsic_zyx 90 -30.25 12.345 deg"), std::string::npos) << r.out;
}

TEST(BusMonitorModbus, RefusesAMapWithoutTheMagicRegister) {
  SKIP_WITHOUT_LIBMODBUS();
  const codec::RegisterMapConfig config = kuka_int32_cdab();
  std::vector<std::uint16_t> map(codec::register_count(config));
  ASSERT_TRUE(codec::encode_output(known_output(), config, map));
  map[codec::reg::kMagic] = 0x1234;
  ModbusPeer peer(config, map);
  const CliResult r = run_cli({"bus-monitor", "modbus", "--address", "127.0.0.1", "--port", peer.port(), "--base", "100",
                               "--count", "1", "--json"},
                              10000);
  expect_one_line_failure(r, 1, "0x1234");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(BusMonitorModbus, AnUnreachableServerIsOneLine) {
  SKIP_WITHOUT_LIBMODBUS();
  const CliResult r = run_cli({"bus-monitor", "modbus", "--address", "127.0.0.1", "--port", std::to_string(free_udp_port()),
                               "--count", "1"},
                              10000);
  expect_one_line_failure(r, 1, "cannot read registers 0..7");
}

TEST(BusMonitorModbus, NotBuiltIsOneLine) {
  if (kHaveLibmodbus) GTEST_SKIP() << "libmodbus is built in";
  expect_one_line_failure(run_cli({"bus-monitor", "modbus", "--address", "127.0.0.1"}), 2, "not built");
}

// ------------------------------------------------------------------------------------- CAN

constexpr std::uint8_t kNode = 3;  // not the default node 1

// Known poses, values chosen by hand; expectations below come from these numbers, not the codec.
core::PoseMsg can_pose(int i) {
  core::PoseMsg p;
  p.sequence = 10 + static_cast<std::uint64_t>(i);
  p.T_parent_child = Eigen::Isometry3d::Identity();
  switch (i) {
    case 0:
      p.status = core::PoseStatus::ok;
      p.quality = 0.5F;
      p.latency_ns = 12'000'000;
      p.T_parent_child.translation() = Eigen::Vector3d(0.1234, -2.5, 1.0);
      p.T_parent_child.linear() = rz_ry_rx(30 * kDeg, -10 * kDeg, 5 * kDeg);
      break;
    case 1:
      p.status = core::PoseStatus::degenerate;
      p.degenerate_axes = 0b000100;
      p.quality = 1.0F;
      p.latency_ns = 300'000'000;  // past 254 ms: sent as 255, flagged
      p.T_parent_child.translation() = Eigen::Vector3d(-0.5, 0, 0.25);
      p.T_parent_child.linear() = rz_ry_rx(-90 * kDeg, 0, 0);
      break;
    case 2:
      p.status = core::PoseStatus::lost;  // still sent: a stale pose must be visible as such
      break;
    default:
      p.status = core::PoseStatus::ok;
      p.quality = 0.25F;
      p.T_parent_child.translation() = Eigen::Vector3d(900.0, 0, 0);  // beyond 838.8607 m: clamped, fault
      break;
  }
  return p;
}

hal::CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t seq) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.data[7] = seq;
  return f;
}

std::vector<std::uint8_t> datagram(const hal::CanFrame& f) {
  std::array<std::uint8_t, hal::socketcan::kUdpCanDatagramBytes> d{};
  hal::socketcan::pack_udp_can(f, d);
  return {d.begin(), d.end()};
}

TEST(BusMonitorCan, DecodesPoseSetsAndHeartbeatsAndCountsGarbage) {
  const std::uint16_t port = free_udp_port();
  // boot-up heartbeat, 4 pose sets, an operational heartbeat, the stopped heartbeat.
  auto cli = std::async(std::launch::async, [port] {
    return run_cli({"bus-monitor", "can", "--udp-port", std::to_string(port), "--node", "3", "--count", "7",
                    "--timeout-ms", "5000", "--json"},
                   10000);
  });
  UdpSender raw(port);
  ASSERT_TRUE(raw.wait_until_bound(0xAA)) << "the monitor never bound its port";  // corrupt #1 (1 byte)
  raw.send(std::vector<std::uint8_t>(5, 0x42));                                  // corrupt #2: wrong size
  std::vector<std::uint8_t> bad_dlc = datagram(frame(0x183, 8, 0));
  bad_dlc[4] = 9;
  raw.send(bad_dlc);  // corrupt #3: dlc 9
  std::vector<std::uint8_t> reserved = datagram(frame(0x183, 8, 0));
  reserved[6] = 1;
  raw.send(reserved);                                      // corrupt #4: reserved byte set
  raw.send(datagram(frame(0x280 + kNode, 7, 0)));          // malformed: a pose frame with dlc 7
  raw.send(datagram(frame(0x181, 8, 0)));                  // node 1's frame: other traffic
  raw.send(datagram(frame(0x180 + kNode, 8, 200)));        // a lone position frame of set 200: torn by the next set

  hal::socketcan::UdpCanBus::Config bc;
  bc.peer_port = port;
  hal::socketcan::UdpCanBus bus(bc);
  ASSERT_TRUE(bus.configure());
  ASSERT_TRUE(bus.start());
  hal::socketcan::CanPoseSink::Config sc;
  sc.layout.node_id = kNode;
  sc.heartbeat_period_ns = 60 * core::kNsPerS;  // only the heartbeats this test asks for
  hal::socketcan::CanPoseSink sink(bus, sc);
  ASSERT_TRUE(sink.configure());
  ASSERT_TRUE(sink.start());  // boot-up heartbeat
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(sink.publish(can_pose(i)));
  ASSERT_TRUE(sink.service(core::monotonic_now_ns() + 61 * core::kNsPerS));  // operational heartbeat
  ASSERT_TRUE(sink.stop());                                                // stopped heartbeat

  const CliResult r = cli.get();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 8U) << r.out;
  EXPECT_EQ(lines[0]["type"].as<std::string>(), "can_heartbeat");
  EXPECT_EQ(lines[0]["state"].as<std::string>(), "boot_up");
  EXPECT_EQ(lines[0]["counter"].as<int>(), 0);
  EXPECT_EQ(lines[5]["state"].as<std::string>(), "operational");
  EXPECT_EQ(lines[5]["counter"].as<int>(), 1);
  EXPECT_EQ(lines[6]["state"].as<std::string>(), "stopped");
  EXPECT_EQ(lines[6]["counter"].as<int>(), 2);

  // Resolutions (docs/can.md): position 0.1 mm, angles 0.01 deg, quaternion 1/8000.
  const auto near = [](const YAML::Node& list, const std::vector<double>& want, double tol) {
    const auto got = list.as<std::vector<double>>();
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], tol) << "value " << k;
  };
  const YAML::Node& p0 = lines[1];
  EXPECT_EQ(p0["type"].as<std::string>(), "can_pose");
  EXPECT_EQ(p0["node"].as<int>(), kNode);
  EXPECT_EQ(p0["seq"].as<int>(), 10);
  EXPECT_EQ(p0["status"].as<std::string>(), "ok");
  EXPECT_NEAR(p0["quality"].as<double>(), 0.5, 1e-9);
  EXPECT_EQ(p0["latency_ms"].as<int>(), 12);
  near(p0["position_m"], {0.1234, -2.5, 1.0}, 0.00005);
  EXPECT_EQ(p0["angles_convention"].as<std::string>(), "intrinsic_zyx");
  near(p0["angles_deg"], {30, -10, 5}, 0.005);
  const Eigen::Quaterniond q0(rz_ry_rx(30 * kDeg, -10 * kDeg, 5 * kDeg));  // w > 0 here
  near(p0["quaternion_wxyz"], {q0.w(), q0.x(), q0.y(), q0.z()}, 0.0000625);
  EXPECT_EQ(p0["torn_sets"].as<int>(), 1) << "the lone frame of set 200";
  EXPECT_EQ(p0["malformed_frames"].as<int>(), 1);

  const YAML::Node& p1 = lines[2];
  EXPECT_EQ(p1["seq"].as<int>(), 11);
  EXPECT_EQ(p1["status"].as<std::string>(), "degenerate");
  EXPECT_EQ(p1["degenerate_axes"].as<int>(), 4);
  EXPECT_EQ(p1["latency_ms"].as<int>(), 255);
  EXPECT_EQ(p1["flags"].as<std::vector<std::string>>(), std::vector<std::string>{"latency_saturated"});
  near(p1["position_m"], {-0.5, 0, 0.25}, 0.00005);
  near(p1["angles_deg"], {-90, 0, 0}, 0.005);
  near(p1["quaternion_wxyz"], {std::cos(M_PI / 4), 0, 0, -std::sin(M_PI / 4)}, 0.0000625);

  EXPECT_EQ(lines[3]["seq"].as<int>(), 12);
  EXPECT_EQ(lines[3]["status"].as<std::string>(), "lost");
  const YAML::Node& p3 = lines[4];
  EXPECT_EQ(p3["seq"].as<int>(), 13);
  EXPECT_EQ(p3["status"].as<std::string>(), "fault") << "a clamped position forces fault";
  EXPECT_EQ(p3["flags"].as<std::vector<std::string>>(), std::vector<std::string>{"position_saturated"});
  near(p3["position_m"], {838.8607, 0, 0}, 0.00005);

  const YAML::Node& s = lines[7];
  EXPECT_EQ(s["type"].as<std::string>(), "summary");
  EXPECT_EQ(s["pose_sets"].as<int>(), 4);
  EXPECT_EQ(s["heartbeats"].as<int>(), 3);
  EXPECT_EQ(s["corrupt"].as<int>(), 4);
  EXPECT_EQ(s["malformed_frames"].as<int>(), 1);
  EXPECT_EQ(s["torn_sets"].as<int>(), 1);
  EXPECT_EQ(s["other_frames"].as<int>(), 1);
  EXPECT_EQ(s["end"].as<std::string>(), "count");
}

TEST(BusMonitorCan, SilenceIsAOneLineFailureAfterTheTimeout) {
  const CliResult r = run_cli({"bus-monitor", "can", "--udp-port", std::to_string(free_udp_port()), "--timeout-ms", "300"},
                              10000);
  expect_one_line_failure(r, 1, "within 300 ms");
}

TEST(BusMonitorCan, SigtermEndsWithASummary) {
  const CliResult r =
      run_cli({"bus-monitor", "can", "--udp-port", std::to_string(free_udp_port()), "--json"}, 10000, 1000);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1U) << r.out;
  EXPECT_EQ(lines[0]["end"].as<std::string>(), "signal");
}

TEST(BusMonitorCan, AMissingInterfaceIsOneLine) {
  const CliResult r = run_cli({"bus-monitor", "can", "--interface", "nosuchcan0", "--count", "1"});
#if EDGEPOSE_HAVE_SOCKETCAN
  expect_one_line_failure(r, 1, "nosuchcan0");  // not_found, or unsupported on a kernel without AF_CAN
#else
  expect_one_line_failure(r, 2, "SocketCAN is not built");
#endif
}

// --------------------------------------------------------------------------------- MAVLink

core::PoseMsg flu_pose(const Eigen::Vector3d& t, const Eigen::Matrix3d& R, std::uint64_t seq) {
  core::PoseMsg p;
  p.status = core::PoseStatus::ok;
  p.sequence = seq;
  p.quality = 0.87F;
  p.t_capture_ns = 5'000'000'000 + static_cast<std::int64_t>(seq) * 100'000'000;
  p.T_parent_child = Eigen::Isometry3d::Identity();
  p.T_parent_child.translation() = t;
  p.T_parent_child.linear() = R;
  return p;
}

TEST(BusMonitorMavlink, DecodesOdometryInFrdAndCountsGarbage) {
  const std::uint16_t port = free_udp_port();
  // HEARTBEAT, then three ODOMETRY.
  auto cli = std::async(std::launch::async, [port] {
    return run_cli({"bus-monitor", "mavlink", "--udp-port", std::to_string(port), "--count", "4", "--timeout-ms", "5000",
                    "--json"},
                   10000);
  });
  UdpSender raw(port);
  ASSERT_TRUE(raw.wait_until_bound(0x55)) << "the monitor never bound its port";  // 1 skipped byte
  std::vector<std::uint8_t> noise(20);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i);  // no 0xFD magic in it
  raw.send(noise);
  // A HEARTBEAT with its checksum broken, and a frame of an id we have no CRC_EXTRA for.
  std::array<std::uint8_t, codec::mavlink::kMaxFrameBytes> buf{};
  auto n = codec::mavlink::encode_message(codec::mavlink::FrameHeader{}, codec::mavlink::Heartbeat{}, buf);
  ASSERT_TRUE(n);
  std::vector<std::uint8_t> bad_crc(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
  bad_crc.back() ^= 0x01;
  raw.send(bad_crc);
  codec::mavlink::FrameHeader unknown;
  unknown.msgid = 77777;
  const std::array<std::uint8_t, 4> payload = {1, 2, 3, 4};
  n = codec::mavlink::encode_frame(unknown, payload, 0x42, buf);
  ASSERT_TRUE(n);
  raw.send(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n)));

  hal::mavlink::MavlinkUdpPoseSink::Config c;
  c.udp.peer_port = port;
  c.udp.bind_address = "127.0.0.1";
  c.mavlink.heartbeat_period_ns = 3600 * core::kNsPerS;  // exactly one, at the first publish
  hal::mavlink::MavlinkUdpPoseSink sink(c);
  ASSERT_TRUE(sink.configure());
  ASSERT_TRUE(sink.start());
  // FLU poses with FRD expectations derived by hand from docs/mavlink.md "Frames: FLU to FRD":
  // up is -z, left is -y, a left yaw is a negative yaw, nose-down pitch is negative, roll keeps its sign.
  ASSERT_TRUE(sink.publish(flu_pose({1, 2, 3}, Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1)));
  ASSERT_TRUE(sink.publish(flu_pose({0, -1, 0.5}, Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(), 2)));
  core::PoseMsg lost = flu_pose({9, 9, 9}, Eigen::Matrix3d::Identity(), 3);
  lost.status = core::PoseStatus::lost;
  ASSERT_TRUE(sink.publish(lost));  // not sent; the next usable pose bumps reset_counter
  ASSERT_TRUE(sink.publish(flu_pose({0, 0, 0}, Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix(), 4)));

  const CliResult r = cli.get();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 5U) << r.out;
  const auto near = [](const YAML::Node& list, const std::vector<double>& want, double tol) {
    const auto got = list.as<std::vector<double>>();
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], tol) << "value " << k;
  };
  EXPECT_EQ(lines[0]["type"].as<std::string>(), "heartbeat");
  EXPECT_EQ(lines[0]["compid"].as<int>(), 197);
  EXPECT_EQ(lines[0]["mav_type"].as<int>(), 18);  // MAV_TYPE_ONBOARD_CONTROLLER

  const YAML::Node& o1 = lines[1];
  EXPECT_EQ(o1["type"].as<std::string>(), "odometry");
  EXPECT_EQ(o1["frame"].as<std::string>(), "LOCAL_FRD");
  EXPECT_EQ(o1["child_frame"].as<std::string>(), "BODY_FRD");
  EXPECT_EQ(o1["time_usec"].as<std::uint64_t>(), 5'100'000U);
  near(o1["position"], {1, -2, -3}, 1e-6);
  near(o1["q"], {std::cos(15 * kDeg), 0, 0, -std::sin(15 * kDeg)}, 1e-6);
  near(o1["rpy_rad"], {0, 0, -30 * kDeg}, 1e-6);
  EXPECT_EQ(o1["reset_counter"].as<int>(), 0);
  EXPECT_EQ(o1["quality"].as<int>(), 87);

  const YAML::Node& o2 = lines[2];
  near(o2["position"], {0, 1, -0.5}, 1e-6);
  near(o2["q"], {std::cos(10 * kDeg), 0, -std::sin(10 * kDeg), 0}, 1e-6);
  near(o2["rpy_rad"], {0, -20 * kDeg, 0}, 1e-6);

  const YAML::Node& o3 = lines[3];
  near(o3["q"], {std::cos(5 * kDeg), std::sin(5 * kDeg), 0, 0}, 1e-6);
  near(o3["rpy_rad"], {10 * kDeg, 0, 0}, 1e-6);
  EXPECT_EQ(o3["reset_counter"].as<int>(), 1) << "a usable pose after a lost one";

  const YAML::Node& s = lines[4];
  EXPECT_EQ(s["type"].as<std::string>(), "summary");
  EXPECT_EQ(s["frames"].as<int>(), 4);
  EXPECT_EQ(s["bad_crc"].as<int>(), 1);
  EXPECT_EQ(s["unknown_id"].as<int>(), 1);
  EXPECT_GE(s["skipped_bytes"].as<int>(), 21) << "the probe byte and the 20 bytes of noise";
  EXPECT_EQ(s["end"].as<std::string>(), "count");
}

TEST(BusMonitorMavlink, SilenceIsAOneLineFailureAfterTheTimeout) {
  const CliResult r =
      run_cli({"bus-monitor", "mavlink", "--udp-port", std::to_string(free_udp_port()), "--timeout-ms", "300"}, 10000);
  expect_one_line_failure(r, 1, "within 300 ms");
}

// ----------------------------------------------------------------------------------- usage

TEST(BusMonitorUsage, ErrorsAreOneLineAndExitTwo) {
  struct Case {
    std::vector<std::string> args;
    std::string mention;
  };
  const std::vector<Case> cases = {
      {{"bus-monitor"}, "name a bus"},
      {{"bus-monitor", "serial"}, "unknown bus 'serial'"},
      {{"bus-monitor", "modbus"}, "--address"},
      {{"bus-monitor", "modbus", "--address", "127.0.0.1", "--udp-port", "5"}, "unknown option --udp-port"},
      {{"bus-monitor", "modbus", "--address", "127.0.0.1", "--port", "70000"}, "--port"},
      {{"bus-monitor", "modbus", "--address", "not-an-ip", "--count", "1"}, kHaveLibmodbus ? "not-an-ip" : "not built"},
      {{"bus-monitor", "can"}, "one of --udp-port"},
      {{"bus-monitor", "can", "--udp-port", "5", "--interface", "can0"}, "one of --udp-port"},
      {{"bus-monitor", "can", "--udp-port", "x"}, "--udp-port"},
      {{"bus-monitor", "can", "--udp-port", "5", "--node", "128"}, "--node"},
      {{"bus-monitor", "mavlink"}, "--udp-port P is required"},
      {{"bus-monitor", "mavlink", "--udp-port", "5", "--count", "-1"}, "--count"},
      {{"bus-monitor", "mavlink", "--udp-port", "5", "--bind", "localhost"}, "localhost"},
      {{"bus-monitor", "mavlink", "--udp-port", "5", "extra"}, "unexpected argument 'extra'"},
      {{"bus-monitor", "mavlink", "--udp-port"}, "--udp-port needs a value"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.back());
    expect_one_line_failure(run_cli(c.args), 2, c.mention);
  }
}

TEST(BusMonitorUsage, HelpNamesEveryBus) {
  for (const char* bus : {"--help", "modbus", "can", "mavlink"}) {
    std::vector<std::string> args = {"bus-monitor", bus};
    if (std::string(bus) != "--help") args.emplace_back("--help");
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << bus;
    EXPECT_NE(r.out.find("usage: edgepose bus-monitor modbus"), std::string::npos) << bus;
    EXPECT_NE(r.out.find("bus-monitor mavlink"), std::string::npos) << bus;
  }
}

}  // namespace
}  // namespace edgepose::test
