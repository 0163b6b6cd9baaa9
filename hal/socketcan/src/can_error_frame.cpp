// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/socketcan/can_error_frame.hpp"

namespace edgepose::hal::socketcan {

int count_error_frame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data, CanStats& stats,
                      CanErrorCounters& counters) noexcept {
  ++stats.error_frames;
  if ((error_class & kErrController) != 0) {
    const std::uint8_t ctrl = data[1];
    if ((ctrl & (kCtrlRxPassive | kCtrlTxPassive)) != 0) ++counters.error_passive;
    if ((ctrl & (kCtrlRxWarning | kCtrlTxWarning)) != 0) ++counters.error_warning;
    if ((ctrl & (kCtrlRxOverflow | kCtrlTxOverflow)) != 0) ++counters.overflows;
  }
  if ((error_class & (kErrProtocol | kErrBusError)) != 0) ++counters.protocol;
  if ((error_class & kErrNoAck) != 0) ++counters.no_ack;
  if ((error_class & (kErrTxTimeout | kErrLostArbitration | kErrTransceiver)) != 0) ++counters.other;
  if ((error_class & kErrBusOff) != 0) {
    ++stats.bus_off;
    return 1;
  }
  if ((error_class & kErrRestarted) != 0) {
    ++counters.restarts;
    return -1;
  }
  return 0;
}

}  // namespace edgepose::hal::socketcan
