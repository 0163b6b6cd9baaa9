// SPDX-License-Identifier: Apache-2.0
// decode_image with OpenCV's codecs for everything that is not PNM.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "edgepose/hal/replay/image_file.hpp"
#include "edgepose/hal/replay/pnm_image.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;

namespace {
bool is_pnm(std::span<const std::byte> bytes) {
  return bytes.size() >= 2 && static_cast<char>(bytes[0]) == 'P' &&
         (static_cast<char>(bytes[1]) == '5' || static_cast<char>(bytes[1]) == '6');
}
}  // namespace

bool image_codecs_available() noexcept { return true; }

core::Result<ImageFileInfo> decode_image(std::span<const std::byte> bytes, std::span<std::byte> out,
                                         const char* path) noexcept {
  if (is_pnm(bytes)) {
    auto info = out.empty() ? parse_pnm_header(bytes, path) : decode_pnm(bytes, out, path);
    if (!info) return fail(info.error());
    return ImageFileInfo{info->width, info->height, info->format, info->stride_bytes};
  }
  try {
    // allocation boundary: OpenCV's decoders allocate internally (row buffers, the decoded Mat).
    const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<std::byte*>(bytes.data()));
    const cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    if (decoded.empty()) return fail(make_error(Errc::corrupt_data, "image_file", "%s: not a decodable image", path));
    ImageFileInfo info;
    info.width = static_cast<std::uint32_t>(decoded.cols);
    info.height = static_cast<std::uint32_t>(decoded.rows);
    switch (decoded.type()) {
      case CV_8UC1: info.format = core::PixelFormat::mono8; break;
      case CV_16UC1: info.format = core::PixelFormat::mono16; break;
      case CV_8UC3: info.format = core::PixelFormat::bgr8; break;
      default:
        return fail(make_error(Errc::unsupported, "image_file", "%s: OpenCV type %d is not mono8/mono16/bgr8", path,
                               decoded.type()));
    }
    info.stride_bytes = info.width * static_cast<std::uint32_t>(core::bytes_per_pixel(info.format));
    if (out.empty()) return info;
    const std::size_t need = std::size_t{info.stride_bytes} * info.height;
    if (out.size() < need) {
      return fail(make_error(Errc::overflow, "image_file", "%s: %ux%u image needs %zu bytes, buffer holds %zu", path,
                             info.width, info.height, need, out.size()));
    }
    cv::Mat dst(decoded.rows, decoded.cols, decoded.type(), out.data());
    decoded.copyTo(dst);
    return info;
  } catch (const cv::Exception& e) {
    return fail(make_error(Errc::corrupt_data, "image_file", "%s: %s", path, e.msg.c_str()));
  }
}

}  // namespace edgepose::hal::replay
