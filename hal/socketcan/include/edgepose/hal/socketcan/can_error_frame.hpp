// SPDX-License-Identifier: Apache-2.0
/// CAN error frames as SocketCAN reports them, and the health counters the buses keep from them.
///
/// Layout from the kernel's include/uapi/linux/can/error.h (documented in
/// Documentation/networking/can.rst, "Network Problem Notifications"): the error class is in
/// the low bits of the id, details in the payload. Used by SocketCanBus and by UdpCanBus, whose
/// datagrams can carry error frames from a simulated controller.
#pragma once

#include <cstdint>

#include "edgepose/hal/can_bus.hpp"

namespace edgepose::hal::socketcan {

/// Flag bits of a SocketCAN can_id (linux/can.h) and of the UdpCanBus datagram id word.
inline constexpr std::uint32_t kCanIdExtended = 0x80000000U;  ///< CAN_EFF_FLAG
inline constexpr std::uint32_t kCanIdRemote = 0x40000000U;    ///< CAN_RTR_FLAG
inline constexpr std::uint32_t kCanIdError = 0x20000000U;     ///< CAN_ERR_FLAG
inline constexpr std::uint32_t kCanIdMask = 0x1FFFFFFFU;      ///< CAN_EFF_MASK

/// Error classes (id bits of an error frame) and controller detail bits (payload byte 1).
inline constexpr std::uint32_t kErrTxTimeout = 0x001;
inline constexpr std::uint32_t kErrLostArbitration = 0x002;
inline constexpr std::uint32_t kErrController = 0x004;
inline constexpr std::uint32_t kErrProtocol = 0x008;
inline constexpr std::uint32_t kErrTransceiver = 0x010;
inline constexpr std::uint32_t kErrNoAck = 0x020;
inline constexpr std::uint32_t kErrBusOff = 0x040;
inline constexpr std::uint32_t kErrBusError = 0x080;
inline constexpr std::uint32_t kErrRestarted = 0x100;
inline constexpr std::uint32_t kErrAllClasses = 0x1FFFFFFFU;  ///< CAN_ERR_MASK: subscribe to every class
inline constexpr std::uint8_t kCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCtrlTxPassive = 0x20;

/// What the error frames said, beyond CanStats' error_frames and bus_off.
struct CanErrorCounters {
  std::uint64_t error_passive = 0;  ///< controller went error-passive (rx or tx)
  std::uint64_t error_warning = 0;  ///< error counters reached the warning level
  std::uint64_t overflows = 0;      ///< controller rx/tx buffer overflow
  std::uint64_t protocol = 0;       ///< protocol violations and bus errors
  std::uint64_t no_ack = 0;         ///< frames nobody acknowledged (no other node on the bus)
  std::uint64_t restarts = 0;       ///< controller restarted after bus-off (restart-ms)
  std::uint64_t other = 0;          ///< tx timeout, lost arbitration, transceiver
};

/// Counts one error frame (error class in `error_class`, payload in `data`) into `stats` and
/// `counters`. Returns +1 when it reports bus-off, -1 when it reports a restart, else 0.
int count_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data, CanStats& stats,
                      CanErrorCounters& counters) noexcept;

}  // namespace edgepose::hal::socketcan
