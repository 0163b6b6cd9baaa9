// SPDX-License-Identifier: Apache-2.0
// decode_image for builds without OpenCV: PNM only, anything else is reported as unsupported.
#include "pnm_image_file.hpp"

namespace edgepose::hal::replay {

bool image_codecs_available() noexcept { return false; }

core::Result<ImageFileInfo> decode_image(std::span<const std::byte> bytes, std::span<std::byte> out,
                                         const char* path) noexcept {
  // Anything starting with 'P' goes to the PNM parser, which names what is wrong with it.
  if (bytes.size() < 2 || static_cast<char>(bytes[0]) != 'P') {
    return core::fail(core::make_error(core::Errc::unsupported, "image_file",
                                       "%s: only PNM images can be read without OpenCV (EDGEPOSE_WITH_OPENCV)", path));
  }
  return decode_pnm_file(bytes, out, path);
}

}  // namespace edgepose::hal::replay
