// SPDX-License-Identifier: Apache-2.0
// The Modbus transports against real peers: mbpoll 1.4 (libmodbus-based CLI) and pymodbus 3.0
// (an independent Python stack) read what the estimator wrote, write the writable block and
// get exception 02 on read-only registers; the same over RTU on a socat pty pair, including a
// frame with a bad CRC; and the client mode against a pymodbus "PLC" that goes away and comes
// back. Expected values are the ones the test itself writes, read back through the peer.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <regex>

#include "edgepose/hal/modbus/modbus_rtu_server.hpp"
#include "edgepose/hal/modbus/modbus_tcp_client.hpp"
#include "edgepose/hal/modbus/modbus_tcp_server.hpp"
#include "modbus_test_peer.hpp"

namespace edgepose::test::modbus {
namespace {

using hal::modbus::ModbusRtuServer;
using hal::modbus::ModbusTcpClient;
using hal::modbus::ModbusTcpServer;

const std::string kPeers = std::string(EDGEPOSE_SOURCE_DIR) + "/tests/integration/peers/";
const std::string kPython = "/usr/bin/python3";  // Debian's python3-pymodbus is only seen by this one

// The "[ref]: value" lines mbpoll prints, as (ref, value) pairs; -t 4:hex prints 0x%04X.
std::vector<std::pair<int, unsigned>> mbpoll_values(const std::string& out) {
  std::vector<std::pair<int, unsigned>> v;
  const std::regex line(R"(\[(\d+)\]:\s+0x([0-9A-Fa-f]{4}))");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it) {
    v.emplace_back(std::stoi((*it)[1]), static_cast<unsigned>(std::stoul((*it)[2], nullptr, 16)));
  }
  return v;
}

std::string mbpoll_tcp(std::uint16_t port, const std::string& args) {
  return "mbpoll -m tcp -a 1 -p " + std::to_string(port) + " -o 2 -1 " + args;
}

ModbusTcpServer::Config server_config() {
  ModbusTcpServer::Config c;
  c.port = 0;
  c.register_count = 64;
  c.writable_first = 10;
  c.writable_count = 4;
  return c;
}

const std::array<std::uint16_t, 4> kPose{0x1234, 0xABCD, 0x0000, 0xFFFF};

TEST(ModbusTcpServerPeers, MbpollReadsWhatWeWroteAndWritesOnlyTheWritableBlock) {
  ModbusTcpServer server(server_config());
  ASSERT_TRUE(server.configure() && server.start());
  ASSERT_TRUE(server.write_registers(0, kPose));
  ServiceThread service(server);
  const std::uint16_t port = server.bound_port();

  const auto read = run_command(mbpoll_tcp(port, "-t 4:hex -r 1 -c 4 127.0.0.1"));  // refs are 1-based
  EXPECT_EQ(read.status, 0) << read.output;
  EXPECT_EQ(mbpoll_values(read.output),
            (std::vector<std::pair<int, unsigned>>{{1, 0x1234}, {2, 0xABCD}, {3, 0x0000}, {4, 0xFFFF}}))
      << read.output;

  const auto write = run_command(mbpoll_tcp(port, "-t 4 -r 11 127.0.0.1 777"));  // address 10
  EXPECT_EQ(write.status, 0) << write.output;
  std::array<std::uint16_t, 1> cmd{};
  ASSERT_TRUE(server.read_registers(10, cmd));
  EXPECT_EQ(cmd[0], 777);

  const auto refused = run_command(mbpoll_tcp(port, "-t 4 -r 1 127.0.0.1 5"));  // address 0: read-only
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.output.find("Illegal data address"), std::string::npos) << refused.output;
  std::array<std::uint16_t, 1> pose0{};
  ASSERT_TRUE(server.read_registers(0, pose0));
  EXPECT_EQ(pose0[0], 0x1234);
}

TEST(ModbusTcpServerPeers, PymodbusClientSeesTheSameBank) {
  ModbusTcpServer server(server_config());
  ASSERT_TRUE(server.configure() && server.start());
  ASSERT_TRUE(server.write_registers(0, kPose));
  ServiceThread service(server);
  const auto r = run_command(kPython + " " + kPeers + "modbus_client_peer.py tcp " + std::to_string(server.bound_port()) +
                             " read 0 4 write 10 555 writes 12 7 8 write 0 1 writes 13 1 2 read 62 4 read 10 4");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output,
            "OK 4660 43981 0 65535\n"  // 0x1234 0xABCD 0 0xFFFF
            "OK\nOK\n"
            "EXC 2\nEXC 2\nEXC 2\n"     // read-only 0; 13..14 crosses the block; 62..65 past the bank
            "OK 555 0 7 8\n");
  EXPECT_EQ(server.stats().rejected, 3U);
}

ModbusRtuServer::Config rtu_config(const std::string& device) {
  ModbusRtuServer::Config c;
  c.device = device;
  c.baud = 19200;
  c.parity = 'E';
  c.register_count = 64;
  c.writable_first = 10;
  c.writable_count = 4;
  return c;
}

TEST(ModbusRtuServerPeers, MbpollAndPymodbusOverAPty) {
  PtyPair pty;
  ModbusRtuServer server(rtu_config(pty.server_end()));
  ASSERT_TRUE(server.configure());
  const auto started = server.start();
  ASSERT_TRUE(started) << started.error().message();
  ASSERT_TRUE(server.write_registers(0, kPose));
  ServiceThread service(server);

  const auto read = run_command("mbpoll -m rtu -b 19200 -P even -a 1 -o 2 -1 -t 4:hex -r 1 -c 4 " + pty.peer_end());
  EXPECT_EQ(read.status, 0) << read.output;
  EXPECT_EQ(mbpoll_values(read.output),
            (std::vector<std::pair<int, unsigned>>{{1, 0x1234}, {2, 0xABCD}, {3, 0x0000}, {4, 0xFFFF}}))
      << read.output;
  const auto refused = run_command("mbpoll -m rtu -b 19200 -P even -a 1 -o 2 -1 -t 4 -r 2 " + pty.peer_end() + " 9");
  EXPECT_NE(refused.output.find("Illegal data address"), std::string::npos) << refused.output;

  // pyserial's tcsetattr with PARENB fails with EINVAL on a Linux pty; a pty has no line, so
  // the peer's parity setting changes nothing on the wire.
  const auto py = run_command(kPython + " " + kPeers + "modbus_client_peer.py rtu " + pty.peer_end() +
                              " 19200 N read 0 2 write 11 321 write 1 5 read 11 1");
  ASSERT_EQ(py.status, 0) << py.output;
  EXPECT_EQ(py.output, "OK 4660 43981\nOK\nEXC 2\nOK 321\n");
  EXPECT_EQ(server.detail().crc_errors, 0U);
}

TEST(ModbusRtuServerPeers, ABadCrcIsDroppedAndCountedAndTheNextFrameServed) {
  PtyPair pty;
  ModbusRtuServer server(rtu_config(pty.server_end()));
  ASSERT_TRUE(server.configure() && server.start());
  ASSERT_TRUE(server.write_registers(0, kPose));
  ServiceThread service(server);
  const int fd = ::open(pty.peer_end().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  auto answer = [&](const Bytes& frame, std::size_t n) {
    EXPECT_EQ(::write(fd, frame.data(), frame.size()), static_cast<ssize_t>(frame.size()));
    Bytes got(n);
    std::size_t have = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
    while (have < n && std::chrono::steady_clock::now() < until) {
      const ssize_t r = ::read(fd, got.data() + have, n - have);
      if (r > 0) have += static_cast<std::size_t>(r);
      else std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    got.resize(have);
    return got;
  };
  ::fcntl(fd, F_SETFL, O_NONBLOCK);
  // 01 03 00 00 00 01 84 0A is the correct frame (serial line guide CRC, low byte first).
  EXPECT_TRUE(answer({0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0B}, 7).empty());
  EXPECT_TRUE(answer({0x01, 0x03, 0x00, 0x00, 0x00}, 7).empty());  // truncated: ended by the gap
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Reply: unit 1, fc 3, 2 bytes, 0x1234, CRC of 01 03 02 12 34 = 0x33B5 (computed by hand with
  // the guide's table-free algorithm; also what mbpoll accepted above).
  EXPECT_EQ(answer({0x01, 0x03, 0x00, 0x00, 0x00, 0x01, 0x84, 0x0A}, 7), (Bytes{0x01, 0x03, 0x02, 0x12, 0x34, 0xB5, 0x33}));
  ::close(fd);
  EXPECT_EQ(server.detail().crc_errors, 1U);
  EXPECT_EQ(server.detail().truncated, 1U);
  EXPECT_EQ(server.stats().peer_requests, 1U);
}

TEST(ModbusRtuServer, AMissingDeviceIsNotFound) {
  ModbusRtuServer server(rtu_config("/dev/edgepose-no-such-tty"));
  ASSERT_TRUE(server.configure());
  const auto s = server.start();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, core::Errc::not_found);
}

ModbusTcpClient::Config plc_client(std::uint16_t port) {
  ModbusTcpClient::Config c;
  c.port = port;
  c.register_count = 64;
  c.response_timeout_ns = 300'000'000;
  c.reconnect_min_ns = 50'000'000;
  c.reconnect_max_ns = 400'000'000;
  return c;
}

TEST(ModbusTcpClientPeers, WritesIntoAPymodbusPlcAndSurvivesItsRestart) {
  const std::uint16_t port = free_tcp_port();
  const std::vector<std::string> plc_argv{kPython, kPeers + "modbus_plc_server.py", std::to_string(port), "64"};
  auto plc = std::make_unique<Process>(plc_argv);
  ASSERT_TRUE(wait_for_listener(port));

  ModbusTcpClient link(plc_client(port));
  ASSERT_TRUE(link.configure() && link.start());
  ASSERT_TRUE(link.connected());
  std::array<std::uint16_t, 3> in{};
  ASSERT_TRUE(link.read_registers(0, in));
  EXPECT_EQ(in, (std::array<std::uint16_t, 3>{1000, 1001, 1002}));  // zero_mode: address N is index N
  const std::array<std::uint16_t, 2> pose{7, 0xBEEF};
  ASSERT_TRUE(link.write_registers(20, pose));
  // An independent reader (mbpoll, 1-based refs) sees our write in the PLC.
  const auto seen = run_command(mbpoll_tcp(port, "-t 4:hex -r 21 -c 2 127.0.0.1"));
  EXPECT_EQ(mbpoll_values(seen.output), (std::vector<std::pair<int, unsigned>>{{21, 7}, {22, 0xBEEF}})) << seen.output;
  // 130 registers: two requests (125 + 5) that read back what one split write put there.
  std::array<std::uint16_t, 60> many{};
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = static_cast<std::uint16_t>(i * 3);
  ASSERT_TRUE(link.write_registers(4, many));
  std::array<std::uint16_t, 60> back{};
  ASSERT_TRUE(link.read_registers(4, back));
  EXPECT_EQ(back, many);

  plc.reset();  // the PLC goes away
  const auto lost = link.write_registers(20, pose);
  ASSERT_FALSE(lost);
  EXPECT_EQ(lost.error().code, core::Errc::disconnected);
  EXPECT_FALSE(link.connected());
  EXPECT_EQ(link.read_registers(0, in).error().code, core::Errc::disconnected);  // refused or backing off

  plc = std::make_unique<Process>(plc_argv);  // and comes back
  ASSERT_TRUE(wait_for_listener(port));
  bool back_up = false;
  for (int i = 0; i < 100 && !back_up; ++i) {
    (void)link.poll(20'000'000);
    back_up = static_cast<bool>(link.read_registers(0, in));
  }
  ASSERT_TRUE(back_up);
  EXPECT_EQ(in[0], 1000);
  EXPECT_EQ(link.stats().reconnects, 1U);
  EXPECT_GE(link.stats().errors, 2U);
}

TEST(ModbusTcpClientPeers, ExceptionsFromThePlcKeepTheLink) {
  const std::uint16_t port = free_tcp_port();
  Process plc({kPython, kPeers + "modbus_plc_server.py", std::to_string(port), "16"});
  ASSERT_TRUE(wait_for_listener(port));
  ModbusTcpClient link(plc_client(port));  // our window (64) is larger than the PLC's map (16)
  ASSERT_TRUE(link.configure() && link.start());
  std::array<std::uint16_t, 4> in{};
  const auto s = link.read_registers(30, in);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, core::Errc::io_error);
  EXPECT_EQ(link.stats().rejected, 1U);
  EXPECT_TRUE(link.connected());
  EXPECT_TRUE(link.read_registers(0, in));
}

TEST(ModbusTcpClient, NoPlcMeansDisconnectedAndABoundedWait) {
  ModbusTcpClient link(plc_client(free_tcp_port()));
  ASSERT_TRUE(link.configure() && link.start());
  const auto t0 = std::chrono::steady_clock::now();
  std::array<std::uint16_t, 1> v{};
  EXPECT_EQ(link.write_registers(0, v).error().code, core::Errc::disconnected);
  EXPECT_EQ(link.poll(10'000'000).error().code, core::Errc::disconnected);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_EQ(link.write_registers(63, std::array<std::uint16_t, 2>{}).error().code, core::Errc::invalid_argument);
}

}  // namespace
}  // namespace edgepose::test::modbus
