// SPDX-License-Identifier: Apache-2.0
// decode_image for builds without OpenCV: PNM only, anything else is reported as unsupported.
#include "edgepose/hal/replay/image_file.hpp"
#include "edgepose/hal/replay/pnm_image.hpp"

namespace edgepose::hal::replay {

bool image_codecs_available() noexcept { return false; }

core::Result<ImageFileInfo> decode_image(std::span<const std::byte> bytes, std::span<std::byte> out,
                                         const char* path) noexcept {
  const bool pnm = bytes.size() >= 2 && static_cast<char>(bytes[0]) == 'P';
  if (!pnm) {
    return core::fail(core::make_error(core::Errc::unsupported, "image_file",
                                       "%s: only PNM images can be read without OpenCV (EDGEPOSE_WITH_OPENCV)", path));
  }
  auto info = out.empty() ? parse_pnm_header(bytes, path) : decode_pnm(bytes, out, path);
  if (!info) return core::fail(info.error());
  return ImageFileInfo{info->width, info->height, info->format, info->stride_bytes};
}

}  // namespace edgepose::hal::replay
