// SPDX-License-Identifier: Apache-2.0
/// ModbusRtuServer: a ModbusLink served to one RTU master over a serial line (RS-485/RS-232, or a pty).
#pragma once

#include <array>
#include <atomic>
#include <string>

#include "edgepose/hal/modbus/link_counters.hpp"
#include "edgepose/hal/modbus/register_bank.hpp"
#include "edgepose/hal/modbus_link.hpp"

typedef struct _modbus modbus_t;  // NOLINT: libmodbus's own opaque type

namespace edgepose::hal::modbus {

/// libmodbus opens the device and sets the line up (termios); this class frames, validates
/// (check_rtu_adu) and answers requests itself, like ModbusTcpServer, from one service thread
/// calling poll(). A frame ends when its function code's length is reached or at an
/// inter-frame gap of 3.5 character times (serial line guide 2.5.1.1; 1.75 ms above 19200 baud).
/// Frames with a bad CRC are dropped and everything up to the next gap is discarded.
///
/// Counters: peer_requests = normal responses; rejected = exception responses + dropped frames
/// (bad CRC, truncated, other unit id; see detail()); errors = failed register calls and
/// serial I/O errors; reconnects stays 0 (a serial line has no connections).
class ModbusRtuServer final : public ModbusLink {
 public:
  struct Config {
    std::string device;                   ///< "/dev/ttyUSB0", "/dev/ttyAMA0", a pty
    int baud = 19200;
    char parity = 'E';                    ///< 'N', 'E' or 'O' (the spec's default is even)
    int data_bits = 8;
    int stop_bits = 1;
    std::uint8_t unit_id = 1;             ///< 1..247; broadcasts (unit 0) are not answered or applied
    std::uint16_t register_count = 256;
    std::uint16_t writable_first = 0;
    std::uint16_t writable_count = 0;
    std::int64_t frame_gap_ns = 0;        ///< 0: 3.5 character times of 11 bits (>= 1.75 ms)
  };

  struct Detail {
    std::uint64_t exceptions_sent = 0;
    std::uint64_t crc_errors = 0;
    std::uint64_t truncated = 0;   ///< frames shorter than their function needs, ended by a gap
    std::uint64_t other_unit = 0;  ///< well-formed frames for another unit id (normal on a shared bus)
  };

  explicit ModbusRtuServer(Config config);
  ~ModbusRtuServer() override;

  std::string_view backend() const noexcept override { return "modbus-rtu-server"; }
  ModbusStats stats() const noexcept override { return counters_.snapshot(); }
  Detail detail() const noexcept;
  /// The gap that ends a frame, from Config.
  std::int64_t frame_gap_ns() const noexcept { return gap_ns_; }

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  core::Status on_write(std::uint16_t address, std::span<const std::uint16_t> values) noexcept override;
  core::Status on_read(std::uint16_t address, std::span<std::uint16_t> out) noexcept override;
  core::Status on_poll(std::int64_t timeout_ns) noexcept override;

  /// Handles complete frames at the front of the buffer; returns how many were handled.
  int take_frames() noexcept;
  void handle(std::span<const std::uint8_t> frame) noexcept;
  void close_line() noexcept;

  Config config_;
  RegisterBank bank_;
  modbus_t* ctx_ = nullptr;
  int fd_ = -1;
  std::int64_t gap_ns_ = 0;
  std::array<std::uint8_t, 2 * kMaxRtuAduBytes> in_{};
  std::size_t used_ = 0;
  bool discarding_ = false;  ///< after a bad frame: drop bytes until the line is silent for a gap
  std::int64_t last_byte_ns_ = 0;
  std::array<std::uint8_t, kMaxRtuAduBytes> out_{};
  LinkCounters counters_;
  std::atomic<std::uint64_t> exceptions_sent_{0}, crc_errors_{0}, truncated_{0}, other_unit_{0};
};

}  // namespace edgepose::hal::modbus
