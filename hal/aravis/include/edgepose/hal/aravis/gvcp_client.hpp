// SPDX-License-Identifier: Apache-2.0
/// GvcpClient: reads GigE Vision bootstrap registers over GVCP (UDP 3956) with a hard deadline.
#pragma once

#include <cstdint>
#include <string>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::aravis {

/// A minimal GVCP READREG client (GigE Vision standard, "GVCP": command header 0x42, flags,
/// command 0x0080 READREG_CMD, length, req_id; acknowledge 0x0081 READREG_ACK with a status
/// word). Reading needs no control privilege, so it can ask a camera that another
/// application controls. AravisFrameSource uses it to tell "no frame yet" from "camera gone"
/// within its own deadline (Aravis's own GVCP retries take seconds), and to find the local
/// interface address that routes to the camera. Never allocates after open().
class GvcpClient {
 public:
  static constexpr std::uint16_t kPort = 3956;
  static constexpr std::uint32_t kVersionRegister = 0x0000;  ///< bootstrap "Version"

  GvcpClient() = default;
  ~GvcpClient();
  GvcpClient(const GvcpClient&) = delete;
  GvcpClient& operator=(const GvcpClient&) = delete;

  /// Opens a UDP socket connected to `ipv4`:port. Errors: invalid_config (not an IPv4
  /// address), io_error (socket/connect failed, errno kept).
  core::Status open(const std::string& ipv4, std::uint16_t port = kPort);
  void close() noexcept;

  /// Reads one 32-bit register. Errors: invalid_state (not open), timeout (no answer within
  /// timeout_ms), disconnected (the host said port unreachable: nothing listens there),
  /// corrupt_data (an answer that is not a READREG_ACK for this request), io_error (the
  /// device answered with a non-zero GVCP status, kept in sys_errno).
  core::Result<std::uint32_t> read_register(std::uint32_t address, int timeout_ms) noexcept;

  /// The local IPv4 address the kernel routes to the camera from, dotted ("127.0.0.1").
  const char* local_address() const noexcept { return local_address_; }

 private:
  int fd_ = -1;
  std::uint16_t next_request_id_ = 1;
  char local_address_[16] = {};
};

}  // namespace edgepose::hal::aravis
