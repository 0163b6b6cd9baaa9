// SPDX-License-Identifier: Apache-2.0
// SocketCAN end to end, in a qemu VM with a real Linux CAN stack (tests/vm/run_in_can_vm.sh):
// the SocketCanBus tests and the live-bus contract on vcan0, and `candump -L vcan0` recording
// what CanPoseSink sent. The capture is decoded here with docs/edgepose.dbc's scaling and
// compared with the poses that were published. Skips (loudly) only when qemu or the kernel
// package cannot be had.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "can_test_poses.hpp"
#include "edgepose/codec/dbc_file.hpp"
#include "edgepose/hal/can_bus.hpp"

namespace edgepose::test {
namespace {

/// Parses candump's log format "(sec.usec) iface ID#HEX" (can-utils lib.c): 3 hex digits for
/// an 11-bit id, 8 for a 29-bit one, R for remote frames.
bool parse_candump_line(const std::string& line, hal::CanFrame& f) {
  std::istringstream in(line);
  std::string stamp, iface, body;
  if (!(in >> stamp >> iface >> body)) return false;
  const std::size_t hash = body.find('#');
  if (hash == std::string::npos) return false;
  const std::string id = body.substr(0, hash);
  const std::string data = body.substr(hash + 1);
  f = {};
  f.id = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
  f.extended = id.size() == 8;
  if (!data.empty() && data[0] == 'R') {
    f.remote = true;
    return true;
  }
  if (data.size() % 2 != 0 || data.size() > 16) return false;
  f.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < f.dlc; ++i) f.data[i] = static_cast<std::uint8_t>(std::stoul(data.substr(2 * i, 2), nullptr, 16));
  return true;
}

int run(const std::string& command, std::string& output) {
  output.clear();
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tail(const std::string& s, std::size_t n = 3000) { return s.size() > n ? s.substr(s.size() - n) : s; }

const char* const kMessages[4] = {"EP_POSITION_XY", "EP_POSITION_Z_STATUS", "EP_ANGLES", "EP_QUATERNION"};

/// Compares every signal of the 50 captured sets with the published poses; value_of(i, k, signal)
/// is the physical value of `signal` in frame k of set i, as a DBC reader decoded it.
void check_poses(const std::function<double(int, int, const char*)>& value_of, const char* source) {
  for (int i = 0; i < kCanVmPoseCount; ++i) {
    const core::PoseMsg want = can_vm_pose(i);
    auto value = [&](int k, const char* signal) { return value_of(i, k, signal); };
    for (int k = 0; k < 4; ++k) EXPECT_EQ(value(k, "Sequence"), static_cast<double>(want.sequence % 256)) << source << ", pose " << i;
    const Eigen::Vector3d t_mm = want.T_parent_child.translation() * 1000.0;
    EXPECT_NEAR(value(0, "PosX"), t_mm.x(), 0.05 + 1e-9) << source << ", pose " << i;
    EXPECT_NEAR(value(0, "PosY"), t_mm.y(), 0.05 + 1e-9) << source << ", pose " << i;
    EXPECT_NEAR(value(1, "PosZ"), t_mm.z(), 0.05 + 1e-9) << source << ", pose " << i;
    EXPECT_EQ(value(1, "Status"), static_cast<double>(want.status)) << source << ", pose " << i;
    EXPECT_EQ(value(1, "DegenerateAxes"), static_cast<double>(want.degenerate_axes));
    EXPECT_NEAR(value(1, "Quality"), want.quality, 0.0025 + 1e-6);
    EXPECT_EQ(value(0, "LatencyMs"), std::round(static_cast<double>(want.latency_ns) / 1e6));
    Eigen::Quaterniond q(want.T_parent_child.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    EXPECT_NEAR(value(3, "QuatW"), q.w(), 0.0000625 + 1e-12) << source << ", pose " << i;
    EXPECT_NEAR(value(3, "QuatX"), q.x(), 0.0000625 + 1e-12) << source << ", pose " << i;
    EXPECT_NEAR(value(3, "QuatY"), q.y(), 0.0000625 + 1e-12) << source << ", pose " << i;
    EXPECT_NEAR(value(3, "QuatZ"), q.z(), 0.0000625 + 1e-12) << source << ", pose " << i;
    const double d2r = std::numbers::pi / 180.0;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(value(2, "Angle1") * d2r, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(value(2, "Angle2") * d2r, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(value(2, "Angle3") * d2r, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_LT(std::abs(Eigen::AngleAxisd(R.transpose() * want.T_parent_child.linear()).angle()), 3 * 0.005 * d2r + 1e-9);
  }
}

TEST(CanVm, SocketCanOnVcanAndTheCandumpCaptureDecodesToThePublishedPoses) {
  const std::string out_dir = EDGEPOSE_CAN_VM_CACHE "/out";
  std::filesystem::remove_all(out_dir);
  const std::string command = std::string(EDGEPOSE_SOURCE_DIR "/tests/vm/run_in_can_vm.sh --timeout 240 --cache " EDGEPOSE_CAN_VM_CACHE
                                          " -- " EDGEPOSE_SOURCE_DIR "/tests/vm/can_vm_suite.sh ") +
                              EDGEPOSE_CAN_VCAN_TESTS + " " + EDGEPOSE_CAN_CONTRACT_TESTS + " " + out_dir;
  std::string output;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = run(command, output);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc == 77) GTEST_SKIP() << "CAN VM not available: " << tail(output, 500);
  ASSERT_EQ(rc, 0) << "VM run failed (rc " << rc << "):\n" << tail(output);
  std::printf("CAN VM run: %.1f s wall (boot, tests, power-off)\n", wall_s);
  EXPECT_NE(output.find("[  PASSED  ]"), std::string::npos) << tail(output);

  auto dbc = codec::load_dbc(EDGEPOSE_SOURCE_DIR "/docs/edgepose.dbc");
  ASSERT_TRUE(dbc) << dbc.error().message();
  std::ifstream log(out_dir + "/candump.log");
  ASSERT_TRUE(log) << "no candump capture in " << out_dir;
  std::vector<hal::CanFrame> frames;
  for (std::string line; std::getline(log, line);) {
    hal::CanFrame f;
    ASSERT_TRUE(parse_candump_line(line, f)) << "candump line: " << line;
    frames.push_back(f);
  }
  // 50 poses x 4 frames + boot-up and stopped heartbeats, in send order.
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kCanVmPoseCount) * 4 + 2);
  const codec::DbcMessage* hb = dbc->message("EP_HEARTBEAT");
  ASSERT_NE(hb, nullptr);
  EXPECT_EQ(frames.front().id, hb->id);
  EXPECT_EQ(codec::physical_value(*hb->signal("NmtState"), frames.front().data), 0.0) << "boot-up first";
  EXPECT_EQ(frames.back().id, hb->id);
  EXPECT_EQ(codec::physical_value(*hb->signal("NmtState"), frames.back().data), 4.0) << "stopped last";

  check_poses(
      [&](int i, int k, const char* signal) {
        const hal::CanFrame& f = frames[1 + 4 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)];
        const codec::DbcMessage* m = dbc->message(kMessages[k]);
        EXPECT_EQ(f.id, m->id) << "pose " << i << " frame " << k;
        const codec::DbcSignal* s = m->signal(signal);
        EXPECT_NE(s, nullptr) << signal;
        return s ? codec::physical_value(*s, f.data) : std::nan("");
      },
      "our DBC reader");

  // The same capture through canmatrix, an independent DBC implementation.
  const int cm_rc = run(std::string(EDGEPOSE_SOURCE_DIR "/tests/integration/can_dbc_canmatrix.py " EDGEPOSE_CAN_VM_CACHE " "
                                    EDGEPOSE_SOURCE_DIR "/docs/edgepose.dbc ") + out_dir + "/candump.log 2>/dev/null",
                        output);
  if (cm_rc == 77) {
    std::printf("NOTE: canmatrix cross-check not run: %s\n", output.c_str());
    return;
  }
  ASSERT_EQ(cm_rc, 0) << output;
  std::vector<std::map<std::string, double>> decoded;
  std::vector<std::string> names;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name, kv;
    words >> name;
    std::map<std::string, double> values;
    while (words >> kv) values[kv.substr(0, kv.find('='))] = std::stod(kv.substr(kv.find('=') + 1));
    names.push_back(name);
    decoded.push_back(values);
  }
  ASSERT_EQ(decoded.size(), frames.size());
  check_poses(
      [&](int i, int k, const char* signal) {
        const std::size_t row = 1 + 4 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k);
        EXPECT_EQ(names[row], kMessages[k]);
        const auto it = decoded[row].find(signal);
        EXPECT_NE(it, decoded[row].end()) << signal;
        return it == decoded[row].end() ? std::nan("") : it->second;
      },
      "canmatrix");
}

}  // namespace
}  // namespace edgepose::test
