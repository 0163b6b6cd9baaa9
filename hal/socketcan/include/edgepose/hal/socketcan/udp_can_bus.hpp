// SPDX-License-Identifier: Apache-2.0
/// UdpCanBus: classic CAN frames over UDP, one frame per 16-byte datagram (host-sim's CAN bus).
///
/// Datagram layout (docs/can.md "CAN over UDP"), all 16 bytes always present:
///   bytes 0..3   id word, big-endian: bits 0..28 identifier, bit 31 extended, bit 30 remote,
///                bit 29 error frame (the flag bits of SocketCAN's can_id)
///   byte  4      dlc, 0..8
///   bytes 5..7   zero
///   bytes 8..15  payload; bytes past dlc are zero when sent and ignored when received
/// Any other size, a dlc above 8, non-zero reserved bytes or an 11-bit frame with a larger id
/// is rejected as corrupt_data and counted in rx_corrupt. Error frames are counted like
/// SocketCanBus counts them (a peer may simulate a controller), never delivered.
#pragma once

#include <netinet/in.h>

#include <array>
#include <cstdint>
#include <string>

#include "edgepose/hal/can_bus.hpp"
#include "edgepose/hal/socketcan/can_error_frame.hpp"

namespace edgepose::hal::socketcan {

inline constexpr std::size_t kUdpCanDatagramBytes = 16;

/// Writes one frame as a datagram (the layout above). Pure; used by the bus and by tests.
void pack_udp_can(const CanFrame& frame, std::array<std::uint8_t, kUdpCanDatagramBytes>& out) noexcept;

class UdpCanBus final : public CanBus {
 public:
  struct Config {
    std::string bind_address = "127.0.0.1";  ///< IPv4 address to receive on (not every address by default)
    std::uint16_t bind_port = 0;             ///< 0: an ephemeral port (see bound_port())
    std::string peer_address = "127.0.0.1";  ///< where send() goes
    std::uint16_t peer_port = 0;             ///< 0: no peer; send() fails with disconnected
  };
  explicit UdpCanBus(Config config) : config_(std::move(config)) {}
  ~UdpCanBus() override;

  std::string_view backend() const noexcept override { return "udp-can"; }
  CanStats stats() const noexcept override { return stats_; }
  const CanErrorCounters& error_counters() const noexcept { return errors_; }
  /// The port receive() listens on (after configure()).
  std::uint16_t bound_port() const noexcept { return bound_port_; }

 private:
  /// Opens and binds the socket. Errors: invalid_config (address not IPv4), io_error (socket, bind).
  core::Status on_configure() override;
  /// Errors: invalid_state, timeout (socket buffer full past the deadline; counted in
  /// timeouts and tx_errors), disconnected (no peer port), io_error (sendto; tx_errors).
  core::Status on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept override;
  /// Errors: invalid_state, timeout (counted), corrupt_data (malformed datagram; rx_corrupt),
  /// disconnected (a bus-off error frame arrived; bus_off), io_error (recv/poll).
  core::Result<CanFrame> on_receive(std::int64_t timeout_ns) noexcept override;
  void close_socket() noexcept;

  Config config_;
  int fd_ = -1;
  std::uint16_t bound_port_ = 0;
  sockaddr_in peer_{};  ///< filled at configure
  CanStats stats_;
  CanErrorCounters errors_;
};

}  // namespace edgepose::hal::socketcan
