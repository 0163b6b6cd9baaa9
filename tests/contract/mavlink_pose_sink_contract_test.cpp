// SPDX-License-Identifier: Apache-2.0
// The shared PoseSink contract (pose_sink_contract_test.cpp, compiled in here unchanged so it
// stays one suite) run against MavlinkUdpPoseSink and MavlinkSerialPoseSink as well.
#include "pose_sink_contract_test.cpp"  // NOLINT: the suite's TEST_Ps and its own backends

#include "edgepose/hal/mavlink/mavlink_pose_sink.hpp"
#include "mavlink_test_peers.hpp"

namespace edgepose::contract {
namespace {

// Peers that live for the whole binary: a UDP receiver and a socat pty pair.
std::uint16_t receiver_port() {
  static test::UdpReceiver receiver;
  return receiver.port();
}
const std::string& pty_a() {
  static test::SocatPtyPair line(test::scratch_dir("mavlink-contract-pty"));
  return line.a();
}

INSTANTIATE_TEST_SUITE_P(
    Mavlink, PoseSinkContract,
    ::testing::Values(SinkCase{"mavlink_udp",
                               [] {
                                 hal::mavlink::MavlinkUdpPoseSink::Config c;
                                 c.udp.peer_port = receiver_port();
                                 return std::make_unique<hal::mavlink::MavlinkUdpPoseSink>(c);
                               }},
                      SinkCase{"mavlink_serial",
                               [] {
                                 hal::mavlink::MavlinkSerialPoseSink::Config c;
                                 c.serial.device = pty_a();
                                 return std::make_unique<hal::mavlink::MavlinkSerialPoseSink>(c);
                               }}),
    [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace edgepose::contract
