// SPDX-License-Identifier: Apache-2.0
/// Health counters every data source keeps; they go on the bus, not into a log line per frame.
#pragma once

#include <cstdint>

namespace edgepose::hal {

struct SourceStats {
  std::uint64_t delivered = 0;       ///< samples handed to the consumer
  std::uint64_t timeouts = 0;        ///< acquire() deadlines that passed with nothing
  std::uint64_t disconnects = 0;     ///< times the device/file went away
  std::uint64_t reconnects = 0;      ///< times data resumed after a disconnect
  std::uint64_t corrupt = 0;         ///< malformed samples rejected (bad packet, bad file)
  std::uint64_t dropped = 0;         ///< whole samples lost (no free buffer, sequence gap)
  std::uint64_t points_dropped = 0;  ///< elements cut because a sample exceeded capacity
  std::uint64_t busy = 0;            ///< acquire() refused because every buffer was lent
};

}  // namespace edgepose::hal
