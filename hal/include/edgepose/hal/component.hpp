// SPDX-License-Identifier: Apache-2.0
/// Component: the configure -> start -> (real-time calls) -> stop lifecycle every HAL backend shares.
#pragma once

#include <cstdint>
#include <string_view>

#include "edgepose/core/result.hpp"

namespace edgepose::hal {

enum class LifecycleState : std::uint8_t { unconfigured, configured, running };

std::string_view to_string(LifecycleState state) noexcept;

/// Base of every HAL interface. The public lifecycle calls are non-virtual: they enforce the
/// order (configure once before start, start before real-time calls, stop from running) and
/// then call the backend's on_*() hooks. configure() and start() may allocate and block;
/// nothing after start() may allocate (tests/alloc checks it).
class Component {
 public:
  virtual ~Component() = default;
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  /// Validates settings, opens files/devices, allocates every buffer the backend will use.
  /// Errors: invalid_state (running), plus whatever the backend reports (invalid_config,
  /// not_found, io_error, corrupt_data, unsupported).
  core::Status configure();
  /// Starts streaming. Errors: invalid_state (not configured or already running), backend errors.
  core::Status start();
  /// Stops streaming; buffers stay allocated so start() may follow. Errors: invalid_state.
  core::Status stop() noexcept;

  LifecycleState state() const noexcept { return state_; }
  /// Backend name for logs: "mock", "replay-pcd", "aravis".
  virtual std::string_view backend() const noexcept = 0;

 protected:
  virtual core::Status on_configure() = 0;
  virtual core::Status on_start() { return {}; }
  virtual void on_stop() noexcept {}

  /// For real-time calls: invalid_state unless running.
  core::Status require_running(const char* where) const noexcept;

 private:
  LifecycleState state_ = LifecycleState::unconfigured;
};

}  // namespace edgepose::hal
