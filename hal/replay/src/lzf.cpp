// SPDX-License-Identifier: Apache-2.0
/// LZF decompressor (see lzf.hpp for the stream format it decodes).
#include "lzf.hpp"

namespace edgepose::hal::replay::detail {

namespace {
constexpr unsigned kMaxLiteralControl = 31;  // control bytes 0..31 announce literal runs
constexpr unsigned kLongLengthField = 7;     // length field value that takes an extra byte
}  // namespace

LzfResult lzf_decompress(std::span<const std::byte> in, std::span<std::byte> out) noexcept {
  LzfResult result;
  std::size_t ip = 0;
  std::size_t op = 0;
  while (ip < in.size()) {
    result.input_offset = ip;
    const unsigned control = std::to_integer<unsigned>(in[ip++]);
    if (control <= kMaxLiteralControl) {
      const std::size_t run = control + 1;
      if (in.size() - ip < run) {
        result.status = LzfStatus::input_truncated;
        break;
      }
      if (out.size() - op < run) {
        result.status = LzfStatus::output_full;
        break;
      }
      for (std::size_t k = 0; k < run; ++k) out[op + k] = in[ip + k];
      ip += run;
      op += run;
      continue;
    }
    std::size_t length = control >> 5;
    if (length == kLongLengthField) {
      if (ip >= in.size()) {
        result.status = LzfStatus::input_truncated;
        break;
      }
      length += std::to_integer<unsigned>(in[ip++]);
    }
    if (ip >= in.size()) {
      result.status = LzfStatus::input_truncated;
      break;
    }
    const std::size_t distance =
        ((std::size_t{control} & 0x1fU) << 8 | std::to_integer<std::size_t>(in[ip++])) + 1;
    length += 2;
    if (distance > op) {
      result.status = LzfStatus::bad_reference;
      break;
    }
    if (out.size() - op < length) {
      result.status = LzfStatus::output_full;
      break;
    }
    // Byte by byte on purpose: a reference may overlap the bytes it is producing (runs).
    for (std::size_t k = 0; k < length; ++k, ++op) out[op] = out[op - distance];
  }
  result.bytes_written = op;
  return result;
}

}  // namespace edgepose::hal::replay::detail
