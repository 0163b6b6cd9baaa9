// SPDX-License-Identifier: Apache-2.0
#include "aravis_error.hpp"

#include <arv.h>

namespace edgepose::hal::aravis {

using core::Errc;

namespace {

Errc code_of(const GError* error) noexcept {
  if (error->domain == ARV_DEVICE_ERROR) {
    switch (error->code) {
      case ARV_DEVICE_ERROR_NOT_CONNECTED:
      case ARV_DEVICE_ERROR_TIMEOUT:  // GVCP retries exhausted: the camera stopped answering
      case ARV_DEVICE_ERROR_TRANSFER_ERROR: return Errc::disconnected;
      case ARV_DEVICE_ERROR_NOT_FOUND: return Errc::not_found;
      case ARV_DEVICE_ERROR_FEATURE_NOT_FOUND: return Errc::unsupported;
      case ARV_DEVICE_ERROR_WRONG_FEATURE:
      case ARV_DEVICE_ERROR_INVALID_PARAMETER: return Errc::invalid_config;
      default: return Errc::io_error;  // protocol error, no stream channel, not controller, ...
    }
  }
  if (error->domain == ARV_GC_ERROR) {
    // GenICam evaluation: out-of-range values, unknown enum entries, read-only nodes.
    return Errc::invalid_config;
  }
  return Errc::io_error;
}

}  // namespace

core::Error take_error(GError* error, const char* what) noexcept {
  if (error == nullptr) return core::make_error(Errc::io_error, "aravis", "%s failed", what);
  core::Error e = core::make_error(code_of(error), "aravis", "%s: %s", what, error->message);
  g_error_free(error);
  return e;
}

}  // namespace edgepose::hal::aravis
