// SPDX-License-Identifier: Apache-2.0
/// UdpScanSource: receives a lidar's UDP data packets on a socket and lends decoded sweeps.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "edgepose/hal/lidar/packet_scan_source.hpp"

struct mmsghdr;
struct iovec;

namespace edgepose::hal::lidar {

/// Binds an IPv4 UDP socket at configure(), then receives with recvmmsg() in batches into
/// fixed packet slots, waiting in poll() no longer than acquire()'s timeout. Datagrams of the
/// wrong size or layout (another sensor, another protocol) are skipped and counted as corrupt.
/// The stream never ends: acquire() gives sweeps or timeout.
class UdpScanSource final : public PacketScanSource {
 public:
  struct Config : PacketSourceOptions {
    std::string bind_address = "0.0.0.0";  ///< IPv4 address to bind (a NIC's address, or 0.0.0.0)
    std::optional<std::uint16_t> port;     ///< nullopt: the decoder's (2368, 7502); 0: ephemeral, see bound_port()
    std::size_t batch = 32;                ///< datagrams per recvmmsg() call (1 .. 1024)
    int receive_buffer_bytes = 4 << 20;    ///< SO_RCVBUF to ask for; 0 keeps the system default
  };
  explicit UdpScanSource(Config config);
  ~UdpScanSource() override;

  std::string_view backend() const noexcept override { return "udp"; }
  /// The port the socket is bound to (after configure()).
  std::uint16_t bound_port() const noexcept { return bound_port_; }

 private:
  core::Status configure_transport(const PacketDecoder& decoder) override;
  core::Status start_transport() override;
  core::Result<Read> next_packet(std::int64_t deadline_ns) noexcept override;
  void close_socket() noexcept;

  Config config_;
  int fd_ = -1;
  std::uint16_t bound_port_ = 0;
  std::size_t slot_bytes_ = 0;
  std::unique_ptr<std::byte[]> slots_;
  std::unique_ptr<mmsghdr[]> messages_;
  std::unique_ptr<iovec[]> iovecs_;
  std::size_t received_ = 0;  // datagrams in the slots from the last recvmmsg()
  std::size_t next_ = 0;      // the next of them to hand out
};

}  // namespace edgepose::hal::lidar
