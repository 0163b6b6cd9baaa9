// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/component.hpp"

namespace edgepose::hal {

using core::Errc;
using core::fail;
using core::make_error;

std::string_view to_string(LifecycleState state) noexcept {
  switch (state) {
    case LifecycleState::unconfigured: return "unconfigured";
    case LifecycleState::configured: return "configured";
    case LifecycleState::running: return "running";
  }
  return "unknown";
}

core::Status Component::configure() {
  if (state_ == LifecycleState::running) {
    return fail(make_error(Errc::invalid_state, "lifecycle", "configure() while running: stop() first"));
  }
  EDGEPOSE_TRY(on_configure());
  state_ = LifecycleState::configured;
  return {};
}

core::Status Component::start() {
  if (state_ != LifecycleState::configured) {
    return fail(make_error(Errc::invalid_state, "lifecycle", "start() in state %s: configure() first",
                           to_string(state_).data()));
  }
  EDGEPOSE_TRY(on_start());
  state_ = LifecycleState::running;
  return {};
}

core::Status Component::stop() noexcept {
  if (state_ != LifecycleState::running) {
    return fail(make_error(Errc::invalid_state, "lifecycle", "stop() in state %s", to_string(state_).data()));
  }
  on_stop();
  state_ = LifecycleState::configured;
  return {};
}

core::Status Component::require_running(const char* where) const noexcept {
  if (state_ != LifecycleState::running) {
    return fail(make_error(Errc::invalid_state, where, "called in state %s: start() first",
                           to_string(state_).data()));
  }
  return {};
}

}  // namespace edgepose::hal
