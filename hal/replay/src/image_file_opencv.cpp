// SPDX-License-Identifier: Apache-2.0
// decode_image with OpenCV's codecs for everything that is not PNM.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pnm_image_file.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;

bool image_codecs_available() noexcept { return true; }

core::Result<ImageFileInfo> decode_image(std::span<const std::byte> bytes, std::span<std::byte> out,
                                         const char* path) noexcept {
  if (looks_like_pnm(bytes)) return decode_pnm_file(bytes, out, path);
  try {
    // allocation boundary: OpenCV's decoders allocate internally (row buffers, the decoded Mat).
    // cv::Mat wraps non-const memory; imdecode only reads it.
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
