// SPDX-License-Identifier: Apache-2.0
/// Parser for binary PNM images (P5 grey, P6 RGB; 8 or 16 bit, big-endian as the format says).
/// The image-folder replay reads these without OpenCV; PNG/JPEG need the OpenCV backend.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::hal::replay {

struct PnmInfo {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  core::PixelFormat format = core::PixelFormat::mono8;  ///< mono8, mono16 or rgb8
  std::uint32_t stride_bytes = 0;                       ///< tightly packed rows
};

/// Reads only the header (to size buffers at configure time).
/// Errors: corrupt_data (not P5/P6, bad numbers, maxval not 1..65535, RGB 16-bit unsupported -> unsupported).
core::Result<PnmInfo> parse_pnm_header(std::span<const std::byte> bytes, const char* path) noexcept;

/// Decodes pixels into `out` (16-bit samples converted to host order).
/// Errors: as parse_pnm_header, truncated (pixel data short), overflow (out too small).
core::Result<PnmInfo> decode_pnm(std::span<const std::byte> bytes, std::span<std::byte> out,
                                 const char* path) noexcept;

}  // namespace edgepose::hal::replay
