// SPDX-License-Identifier: Apache-2.0
#include "can_output.hpp"

namespace edgepose::tools {

CanOutput::CanOutput(std::unique_ptr<hal::CanBus> bus, hal::socketcan::CanPoseSink::Config config, const hal::Clock& clock)
    : bus_(std::move(bus)), sink_(*bus_, config), clock_(clock) {}

hal::SinkStats CanOutput::stats() const noexcept {
  std::lock_guard lock(mutex_);
  return sink_.stats();
}

core::Status CanOutput::on_configure() {
  EDGEPOSE_TRY(bus_->configure());
  return sink_.configure();
}

core::Status CanOutput::on_start() {
  std::lock_guard lock(mutex_);
  EDGEPOSE_TRY(bus_->start());  // the sink's boot-up heartbeat needs a running bus
  return sink_.start();
}

void CanOutput::on_stop() noexcept {
  std::lock_guard lock(mutex_);
  (void)sink_.stop();  // sends the "stopped" heartbeat while the bus still runs
  (void)bus_->stop();
}

core::Status CanOutput::on_publish(const core::PoseMsg& pose) noexcept {
  std::lock_guard lock(mutex_);
  return sink_.publish(pose);
}

core::Status CanOutput::service(std::int64_t /*wait_ns*/) noexcept {
  std::lock_guard lock(mutex_);
  return sink_.service(clock_.now_ns());
}

}  // namespace edgepose::tools
