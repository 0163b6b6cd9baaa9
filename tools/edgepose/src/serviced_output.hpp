// SPDX-License-Identifier: Apache-2.0
/// ServicedOutput: an output with work besides publish() (serving a Modbus peer, sending
/// heartbeats), done by the runner's service thread so it goes on while the pipeline is busy
/// or stalled. Implementations are thread-safe against their own publish().
#pragma once

#include <cstdint>

#include "edgepose/codec/modbus_register_map.hpp"
#include "edgepose/core/result.hpp"

namespace edgepose::tools {

class ServicedOutput {
 public:
  virtual ~ServicedOutput() = default;
  /// One round of the output's own work, waiting at most wait_ns for its bus.
  virtual core::Status service(std::int64_t wait_ns) noexcept = 0;
  /// True when service() waits on its bus (a server polling its sockets): the service thread
  /// then loops straight back instead of sleeping, so requests are answered at once.
  virtual bool waits_in_service() const noexcept { return false; }
  /// The runner's health counters, for outputs that carry them (the Modbus map does).
  virtual void set_health(const codec::CellHealth& /*health*/) noexcept {}
};

}  // namespace edgepose::tools
