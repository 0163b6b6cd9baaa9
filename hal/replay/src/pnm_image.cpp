// SPDX-License-Identifier: Apache-2.0
/// Binary PNM (P5 grey, P6 RGB) header parser and pixel decoder.
#include "edgepose/hal/replay/pnm_image.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

namespace edgepose::hal::replay {

namespace {

constexpr const char* kWhere = "pnm_image";
constexpr std::uint32_t kMaxVal8 = 255;
constexpr std::uint32_t kMaxVal16 = 65535;

constexpr bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/// Walks the header's whitespace, '#' comments and decimal numbers.
class HeaderReader {
 public:
  explicit HeaderReader(std::span<const std::byte> bytes) noexcept
      : text_(reinterpret_cast<const char*>(bytes.data())), size_(bytes.size()) {}

  /// The next number; false if the header ends or holds something else, or it exceeds 32 bits.
  bool next_number(std::uint32_t& value) noexcept {
    skip_space_and_comments();
    if (pos_ >= size_ || text_[pos_] < '0' || text_[pos_] > '9') return false;
    std::uint64_t v = 0;
    while (pos_ < size_ && text_[pos_] >= '0' && text_[pos_] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(text_[pos_++] - '0');
      if (v > std::numeric_limits<std::uint32_t>::max()) return false;
    }
    value = static_cast<std::uint32_t>(v);
    return true;
  }

  /// Consumes the single whitespace byte that separates maxval from the pixels.
  bool end_of_header() noexcept {
    if (pos_ >= size_ || !is_space(text_[pos_])) return false;
    ++pos_;
    return true;
  }

  void skip(std::size_t n) noexcept { pos_ += n; }
  std::size_t offset() const noexcept { return pos_; }

 private:
  void skip_space_and_comments() noexcept {
    while (pos_ < size_) {
      if (text_[pos_] == '#') {
        while (pos_ < size_ && text_[pos_] != '\n') ++pos_;
      } else if (is_space(text_[pos_])) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  const char* text_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

tl::unexpected<core::Error> bad_number(const char* path, const char* what) noexcept {
  return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                     "%s: PNM header has no valid %s (decimal number expected)", path, what));
}

core::Result<PnmInfo> read_header(std::span<const std::byte> bytes, const char* path,
                                  std::size_t& data_offset) noexcept {
  if (path == nullptr) path = "<memory>";
  const bool magic_ok = bytes.size() >= 2 && std::to_integer<char>(bytes[0]) == 'P' &&
                        (std::to_integer<char>(bytes[1]) == '5' || std::to_integer<char>(bytes[1]) == '6');
  if (!magic_ok) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: not a binary PNM image (magic must be P5 or P6)", path));
  }
  const bool rgb = std::to_integer<char>(bytes[1]) == '6';
  HeaderReader reader(bytes);
  reader.skip(2);
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t maxval = 0;
  if (!reader.next_number(width)) return bad_number(path, "width");
  if (!reader.next_number(height)) return bad_number(path, "height");
  if (!reader.next_number(maxval)) return bad_number(path, "maxval");
  if (!reader.end_of_header()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: PNM header must end with one whitespace byte after maxval", path));
  }
  if (width == 0 || height == 0) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: PNM size %ux%u is empty", path,
                                       width, height));
  }
  if (maxval == 0 || maxval > kMaxVal16) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: PNM maxval %u is not 1..65535", path,
                                       maxval));
  }
  const bool wide = maxval > kMaxVal8;
  if (rgb && wide) {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere,
                                       "%s: 16-bit RGB PNM (P6 maxval %u) is not supported, only 8-bit", path,
                                       maxval));
  }
  PnmInfo info;
  info.width = width;
  info.height = height;
  info.format = rgb ? core::PixelFormat::rgb8 : (wide ? core::PixelFormat::mono16 : core::PixelFormat::mono8);
  const std::uint64_t stride = std::uint64_t{width} * core::bytes_per_pixel(info.format);
  if (stride > std::numeric_limits<std::uint32_t>::max()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: PNM width %u is too large", path,
                                       width));
  }
  info.stride_bytes = static_cast<std::uint32_t>(stride);
  data_offset = reader.offset();
  return info;
}

}  // namespace

core::Result<PnmInfo> parse_pnm_header(std::span<const std::byte> bytes, const char* path) noexcept {
  std::size_t data_offset = 0;
  return read_header(bytes, path, data_offset);
}

core::Result<PnmInfo> decode_pnm(std::span<const std::byte> bytes, std::span<std::byte> out,
                                 const char* path) noexcept {
  std::size_t data_offset = 0;
  const core::Result<PnmInfo> header = read_header(bytes, path, data_offset);
  if (!header) return header;
  if (path == nullptr) path = "<memory>";
  const PnmInfo& info = *header;
  // Both factors are below 2^32, so the product fits.
  const std::uint64_t needed = std::uint64_t{info.stride_bytes} * info.height;
  const std::size_t available = bytes.size() - data_offset;
  if (available < needed) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                       "%s: %ux%u image needs %llu pixel bytes but only %zu follow the header", path,
                                       info.width, info.height, static_cast<unsigned long long>(needed), available));
  }
  if (out.size() < needed) {
    return core::fail(core::make_error(core::Errc::overflow, kWhere,
                                       "%s: %ux%u image needs %llu bytes, the output buffer holds %zu", path,
                                       info.width, info.height, static_cast<unsigned long long>(needed), out.size()));
  }
  const std::byte* src = bytes.data() + data_offset;
  const std::size_t size = static_cast<std::size_t>(needed);
  if (info.format != core::PixelFormat::mono16) {
    std::memcpy(out.data(), src, size);
    return info;
  }
  // PNM stores 16-bit samples most significant byte first, whatever the host.
  for (std::size_t i = 0; i < size; i += 2) {
    const auto sample = static_cast<std::uint16_t>(std::to_integer<unsigned>(src[i]) << 8 |
                                                   std::to_integer<unsigned>(src[i + 1]));
    std::memcpy(out.data() + i, &sample, sizeof sample);
  }
  return info;
}

}  // namespace edgepose::hal::replay
