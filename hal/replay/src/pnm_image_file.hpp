// SPDX-License-Identifier: Apache-2.0
// The PNM half of decode_image(), shared by the OpenCV and the PNM-only builds. Private to hal/replay.
#pragma once

#include "edgepose/hal/replay/image_file.hpp"
#include "edgepose/hal/replay/pnm_image.hpp"

namespace edgepose::hal::replay {

/// True when `bytes` start like a binary PNM (P5 or P6).
inline bool looks_like_pnm(std::span<const std::byte> bytes) noexcept {
  return bytes.size() >= 2 && static_cast<char>(bytes[0]) == 'P' &&
         (static_cast<char>(bytes[1]) == '5' || static_cast<char>(bytes[1]) == '6');
}

/// decode_image() for a PNM file: only the header when `out` is empty.
inline core::Result<ImageFileInfo> decode_pnm_file(std::span<const std::byte> bytes, std::span<std::byte> out,
                                                   const char* path) noexcept {
  auto info = out.empty() ? parse_pnm_header(bytes, path) : decode_pnm(bytes, out, path);
  if (!info) return core::fail(info.error());
  return ImageFileInfo{info->width, info->height, info->format, info->stride_bytes};
}

}  // namespace edgepose::hal::replay
