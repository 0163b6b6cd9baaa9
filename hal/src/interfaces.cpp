// SPDX-License-Identifier: Apache-2.0
// The non-virtual real-time entry points of each interface: state check, then the backend.
#include "edgepose/hal/can_bus.hpp"
#include "edgepose/hal/frame_source.hpp"
#include "edgepose/hal/modbus_link.hpp"
#include "edgepose/hal/pose_sink.hpp"
#include "edgepose/hal/rgbd_source.hpp"
#include "edgepose/hal/scan_source.hpp"

namespace edgepose::hal {

using core::Errc;
using core::fail;
using core::make_error;

core::Result<Scan> ScanSource::acquire(std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("ScanSource::acquire"));
  return on_acquire(timeout_ns);
}
core::Status ScanSource::release(const Scan& scan) noexcept { return on_release(scan); }

core::Result<Frame> FrameSource::acquire(std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("FrameSource::acquire"));
  return on_acquire(timeout_ns);
}
core::Status FrameSource::release(const Frame& frame) noexcept { return on_release(frame); }

core::Result<RgbdFrame> RgbdSource::acquire(std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("RgbdSource::acquire"));
  return on_acquire(timeout_ns);
}
core::Status RgbdSource::release(const RgbdFrame& frame) noexcept { return on_release(frame); }

core::Status PoseSink::publish(const core::PoseMsg& pose) noexcept {
  EDGEPOSE_TRY(require_running("PoseSink::publish"));
  return on_publish(pose);
}

core::Status CanBus::send(const CanFrame& frame, std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("CanBus::send"));
  const std::uint32_t max_id = frame.extended ? 0x1FFFFFFFU : 0x7FFU;
  if (frame.dlc > 8 || frame.id > max_id) {
    return fail(make_error(Errc::invalid_argument, "CanBus::send", "id 0x%X dlc %u out of range",
                           frame.id, unsigned{frame.dlc}));
  }
  return on_send(frame, timeout_ns);
}
core::Result<CanFrame> CanBus::receive(std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("CanBus::receive"));
  return on_receive(timeout_ns);
}

core::Status ModbusLink::write_registers(std::uint16_t address, std::span<const std::uint16_t> values) noexcept {
  EDGEPOSE_TRY(require_running("ModbusLink::write_registers"));
  return on_write(address, values);
}
core::Status ModbusLink::read_registers(std::uint16_t address, std::span<std::uint16_t> out) noexcept {
  EDGEPOSE_TRY(require_running("ModbusLink::read_registers"));
  return on_read(address, out);
}
core::Status ModbusLink::poll(std::int64_t timeout_ns) noexcept {
  EDGEPOSE_TRY(require_running("ModbusLink::poll"));
  return on_poll(timeout_ns);
}

}  // namespace edgepose::hal
