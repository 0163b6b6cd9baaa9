// SPDX-License-Identifier: Apache-2.0
/// Image files for replay: PNM natively, PNG/JPEG/TIFF through OpenCV when it is built in.
#pragma once

#include <cstddef>
#include <span>

#include "edgepose/core/result.hpp"
#include "edgepose/core/views.hpp"

namespace edgepose::hal::replay {

struct ImageFileInfo {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  core::PixelFormat format = core::PixelFormat::mono8;  ///< mono8, mono16, rgb8 or bgr8
  std::uint32_t stride_bytes = 0;                       ///< tightly packed rows
};

/// True when this build decodes compressed formats (PNG, JPEG) as well as PNM.
bool image_codecs_available() noexcept;

/// Decodes `bytes` (the whole file) into `out`, tightly packed. Colour PNG/JPEG come out bgr8
/// (OpenCV's order), colour PNM rgb8; 16-bit grey stays mono16.
/// Errors: corrupt_data (not an image), truncated, unsupported (compressed format without
/// OpenCV, or a pixel layout outside the four above), overflow (`out` too small).
/// An empty `out` only reads the size and format (for sizing buffers at configure time).
core::Result<ImageFileInfo> decode_image(std::span<const std::byte> bytes, std::span<std::byte> out,
                                         const char* path) noexcept;

}  // namespace edgepose::hal::replay
