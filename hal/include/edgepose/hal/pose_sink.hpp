// SPDX-License-Identifier: Apache-2.0
/// PoseSink: a consumer of PoseMsg (Modbus, CAN, MAVLink, recorders).
#pragma once

#include <cstdint>

#include "edgepose/core/pose.hpp"
#include "edgepose/hal/component.hpp"

namespace edgepose::hal {

struct SinkStats {
  std::uint64_t published = 0;  ///< messages handed on successfully
  std::uint64_t failed = 0;     ///< publish() calls that returned an error
  std::uint64_t dropped = 0;    ///< messages discarded (recorder full, queue full)
};

class PoseSink : public Component {
 public:
  /// Hands one pose on; bounded in time, never allocates. Errors: invalid_state (not running),
  /// io_error / disconnected (transport failed, counted), overflow (recorder full, counted).
  core::Status publish(const core::PoseMsg& pose) noexcept;
  virtual SinkStats stats() const noexcept = 0;

 protected:
  virtual core::Status on_publish(const core::PoseMsg& pose) noexcept = 0;
};

}  // namespace edgepose::hal
