// SPDX-License-Identifier: Apache-2.0
/// Translation of Aravis/GLib GError values into edgepose Errors, at the backend's edge.
#pragma once

#include <glib.h>

#include "edgepose/core/error.hpp"

namespace edgepose::hal::aravis {

/// Maps `error` (ARV_DEVICE_ERROR, ARV_GC_ERROR, G_IO_ERROR, ...) to an Errc, keeps its
/// message in the detail after `what`, and frees it. A null error gives io_error.
core::Error take_error(GError* error, const char* what) noexcept;

}  // namespace edgepose::hal::aravis
