// SPDX-License-Identifier: Apache-2.0
/// SerialChannel: MAVLink over a UART (a flight controller's TELEM port), raw 8N1 through termios.
#pragma once

#include <cstdint>
#include <string>

#include "edgepose/hal/mavlink/byte_channel.hpp"

namespace edgepose::hal::mavlink {

/// Opens the device non-blocking, raw (no echo, no line discipline), 8 data bits, no parity,
/// 1 stop bit, no flow control, at the configured baud. write() waits in poll() for room, at
/// most write_timeout_ns; a frame cut short by the timeout is counted by the sink and the
/// receiver's parser resyncs on the next magic byte.
class SerialChannel final : public ByteChannel {
 public:
  struct Config {
    std::string device;                      ///< "/dev/ttyTHS1", "/dev/ttyUSB0", a pty
    std::uint32_t baud = 921600;             ///< 9600 .. 4000000, one of the termios rates
    std::int64_t write_timeout_ns = 50'000'000;  ///< longest a write may wait for the line
  };
  explicit SerialChannel(Config config) : config_(std::move(config)) {}
  ~SerialChannel() override { close(); }

  core::Status open() override;
  core::Status write(std::span<const std::uint8_t> bytes) noexcept override;
  core::Result<std::size_t> read(std::span<std::uint8_t> out, std::int64_t timeout_ns) noexcept override;
  void close() noexcept override;
  std::string_view kind() const noexcept override { return "serial"; }

 private:
  Config config_;
  int fd_ = -1;
};

}  // namespace edgepose::hal::mavlink
