// SPDX-License-Identifier: Apache-2.0
/// CanOutput: a board's CAN output, owning its bus (SocketCAN or CAN-over-UDP) and the
/// CanPoseSink that writes docs/can.md's frames on it; the service thread keeps the
/// heartbeat going.
#pragma once

#include <memory>
#include <mutex>

#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/socketcan/can_pose_sink.hpp"
#include "serviced_output.hpp"

namespace edgepose::tools {

class CanOutput final : public hal::PoseSink, public ServicedOutput {
 public:
  CanOutput(std::unique_ptr<hal::CanBus> bus, hal::socketcan::CanPoseSink::Config config, const hal::Clock& clock);

  std::string_view backend() const noexcept override { return bus_->backend(); }
  hal::SinkStats stats() const noexcept override;
  /// Sends the heartbeat when due. Errors: the sink's (invalid_state, bus errors).
  core::Status service(std::int64_t wait_ns) noexcept override;

 private:
  core::Status on_configure() override;
  core::Status on_start() override;
  void on_stop() noexcept override;
  core::Status on_publish(const core::PoseMsg& pose) noexcept override;

  std::unique_ptr<hal::CanBus> bus_;
  hal::socketcan::CanPoseSink sink_;
  const hal::Clock& clock_;
  mutable std::mutex mutex_;  // the sink is single-threaded: publish and service share it
};

}  // namespace edgepose::tools
