// SPDX-License-Identifier: Apache-2.0
/// UdpChannel: MAVLink over UDP to one peer (a ground station or a flight controller's UDP port).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "edgepose/hal/mavlink/byte_channel.hpp"

namespace edgepose::hal::mavlink {

/// An IPv4 UDP socket connect()ed to the peer, so send errors (ICMP port unreachable) come back
/// as `disconnected` and only the peer's datagrams are read. Sends are non-blocking: a full
/// socket buffer is a `timeout`, never a wait.
class UdpChannel final : public ByteChannel {
 public:
  struct Config {
    std::string peer_address = "127.0.0.1";  ///< IPv4 address of the receiver
    std::uint16_t peer_port = 14550;         ///< 14550: the usual ground-station / companion port
    std::string bind_address = "0.0.0.0";    ///< local address to bind
    std::optional<std::uint16_t> bind_port;  ///< nullopt: an ephemeral port
  };
  explicit UdpChannel(Config config) : config_(std::move(config)) {}
  ~UdpChannel() override { close(); }

  core::Status open() override;
  core::Status write(std::span<const std::uint8_t> bytes) noexcept override;
  core::Result<std::size_t> read(std::span<std::uint8_t> out, std::int64_t timeout_ns) noexcept override;
  void close() noexcept override;
  std::string_view kind() const noexcept override { return "udp"; }
  /// The local port after open().
  std::uint16_t bound_port() const noexcept { return bound_port_; }

 private:
  Config config_;
  int fd_ = -1;
  std::uint16_t bound_port_ = 0;
};

}  // namespace edgepose::hal::mavlink
