// SPDX-License-Identifier: Apache-2.0
/// LZF decompressor for PCD binary_compressed data, written from the LZF stream format.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace edgepose::hal::replay::detail {

enum class LzfStatus : std::uint8_t {
  ok,
  input_truncated,  ///< a literal run or back reference needs bytes past the input's end
  output_full,      ///< the stream expands to more than `out` holds
  bad_reference,    ///< a back reference points before the start of the output
};

struct LzfResult {
  LzfStatus status = LzfStatus::ok;
  std::size_t bytes_written = 0;  ///< output produced before success or failure
  std::size_t input_offset = 0;   ///< where in the input the failing chunk starts
};

/// Decodes an LZF stream into `out`. Each chunk starts with a control byte c:
/// c < 32: c + 1 literal bytes follow; otherwise a back reference of length (c >> 5) + 2,
/// where a length field of 7 takes an extra byte that is added, and the distance is
/// ((c & 0x1f) << 8 | next byte) + 1 bytes behind the current output position.
LzfResult lzf_decompress(std::span<const std::byte> in, std::span<std::byte> out) noexcept;

}  // namespace edgepose::hal::replay::detail
