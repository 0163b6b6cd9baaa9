// SPDX-License-Identifier: Apache-2.0
/// LinkCounters: ModbusStats as relaxed atomics, bumped by the service thread and read by stats() anywhere.
#pragma once

#include <atomic>

#include "edgepose/core/result.hpp"

#include "edgepose/hal/modbus_link.hpp"

namespace edgepose::hal::modbus {

struct LinkCounters {
  std::atomic<std::uint64_t> writes{0};
  std::atomic<std::uint64_t> reads{0};
  std::atomic<std::uint64_t> peer_requests{0};
  std::atomic<std::uint64_t> errors{0};
  std::atomic<std::uint64_t> rejected{0};
  std::atomic<std::uint64_t> reconnects{0};

  static void bump(std::atomic<std::uint64_t>& counter) noexcept { counter.fetch_add(1, std::memory_order_relaxed); }
  /// Counts a call's outcome: `on_success` when it succeeded, `errors` when not; returns it.
  core::Status count(core::Status status, std::atomic<std::uint64_t>& on_success) noexcept {
    bump(status ? on_success : errors);
    return status;
  }

  ModbusStats snapshot() const noexcept {
    ModbusStats s;
    s.writes = writes.load(std::memory_order_relaxed);
    s.reads = reads.load(std::memory_order_relaxed);
    s.peer_requests = peer_requests.load(std::memory_order_relaxed);
    s.errors = errors.load(std::memory_order_relaxed);
    s.rejected = rejected.load(std::memory_order_relaxed);
    s.reconnects = reconnects.load(std::memory_order_relaxed);
    return s;
  }
};

}  // namespace edgepose::hal::modbus
