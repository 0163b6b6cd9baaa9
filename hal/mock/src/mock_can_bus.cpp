// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_can_bus.hpp"

#include "edgepose/core/time.hpp"

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

core::Status MockCanBus::on_configure() {
  for (const RxStep& step : config_.rx_script) {
    if (step.kind == RxStep::Kind::frame && step.frame.dlc > 8) {
      return fail(make_error(Errc::invalid_config, "mock_can", "scripted frame 0x%X has dlc %u > 8",
                             step.frame.id, unsigned{step.frame.dlc}));
    }
  }
  sent_.clear();
  sent_.reserve(config_.tx_capacity);
  rx_position_ = 0;
  return {};
}

core::Status MockCanBus::on_send(const CanFrame& frame, std::int64_t /*timeout_ns*/) noexcept {
  if (bus_off_) {
    ++stats_.tx_errors;
    return fail(make_error(Errc::disconnected, "mock_can", "bus off"));
  }
  if (sent_.size() == config_.tx_capacity) {
    ++stats_.tx_errors;
    return fail(make_error(Errc::overflow, "mock_can", "tx recorder full (%zu frames)", config_.tx_capacity));
  }
  sent_.push_back(frame);
  ++stats_.tx;
  return {};
}

core::Result<CanFrame> MockCanBus::on_receive(std::int64_t /*timeout_ns*/) noexcept {
  if (rx_position_ == config_.rx_script.size()) {
    return fail(make_error(Errc::end_of_stream, "mock_can", "rx script ended"));
  }
  const RxStep& step = config_.rx_script[rx_position_++];
  switch (step.kind) {
    case RxStep::Kind::frame: {
      ++stats_.rx;
      CanFrame frame = step.frame;
      frame.t_host_ns = core::monotonic_now_ns();
      return frame;
    }
    case RxStep::Kind::timeout:
      ++stats_.timeouts;
      return fail(make_error(Errc::timeout, "mock_can", "scripted timeout"));
    case RxStep::Kind::bus_off:
      ++stats_.bus_off;
      return fail(make_error(Errc::disconnected, "mock_can", "scripted bus off"));
    case RxStep::Kind::error_frame:
      ++stats_.error_frames;
      return fail(make_error(Errc::corrupt_data, "mock_can", "scripted error frame"));
  }
  return fail(make_error(Errc::invalid_state, "mock_can", "unknown step"));
}

}  // namespace edgepose::hal::mock
