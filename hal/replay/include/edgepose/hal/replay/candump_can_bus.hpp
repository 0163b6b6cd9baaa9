// SPDX-License-Identifier: Apache-2.0
/// CandumpCanBus: receives the frames of a `candump -l` log; writes sent frames as such a log.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "edgepose/hal/can_bus.hpp"

namespace edgepose::hal::replay {

/// Parses one log line "(1436509052.249713) vcan0 123#DEADBEEF" (also 29-bit ids of 8 hex
/// digits, "123#R" remote frames). Error frames (CAN_ERR_FLAG 0x20000000 in the id) come back
/// with `error_frame` set. Errors: corrupt_data (malformed; CAN FD "##" is unsupported).
struct CandumpRecord {
  CanFrame frame;
  double t_log_s = 0;
  bool error_frame = false;
};
core::Result<CandumpRecord> parse_candump_line(std::string_view line) noexcept;

class CandumpCanBus final : public CanBus {
 public:
  struct Config {
    std::string rx_log;  ///< frames to receive; empty: receive() always times out
    std::string tx_log;  ///< where sent frames are written; empty: sent frames are only counted
    std::string interface_name = "replay0";  ///< written into tx_log lines
  };
  explicit CandumpCanBus(Config config) : config_(std::move(config)) {}
  ~CandumpCanBus() override;

  std::string_view backend() const noexcept override { return "replay-candump"; }
  CanStats stats() const noexcept override { return stats_; }

 private:
  core::Status on_configure() override;
  void on_stop() noexcept override;
  core::Status on_send(const CanFrame& frame, std::int64_t timeout_ns) noexcept override;
  core::Result<CanFrame> on_receive(std::int64_t timeout_ns) noexcept override;

  Config config_;
  std::vector<CandumpRecord> records_;
  std::size_t rx_position_ = 0;
  std::FILE* tx_file_ = nullptr;
  CanStats stats_;
};

}  // namespace edgepose::hal::replay
