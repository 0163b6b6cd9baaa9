// SPDX-License-Identifier: Apache-2.0
/// Reads a whole file into a caller-owned buffer with POSIX calls: no allocation, clear errors.
#pragma once

#include <cstddef>
#include <span>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::replay {

/// Reads `path` into `buffer`; returns the byte count.
/// Errors: not_found (no such file), io_error (open/read failed, errno kept),
/// overflow (file larger than the buffer: raise the board's capacity).
/// Every error's detail starts with the path.
core::Result<std::size_t> read_file_into(const char* path, std::span<std::byte> buffer) noexcept;

}  // namespace edgepose::hal::replay
