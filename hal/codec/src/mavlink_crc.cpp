// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/mavlink_crc.hpp"

namespace edgepose::codec::mavlink {

// CRC-16/MCRF4XX by its definition: reflected input and output, so each byte enters at the
// low end and bits leave least significant first; polynomial 0x1021 reflected is 0x8408.
std::uint16_t crc_accumulate(std::uint16_t crc, std::uint8_t byte) noexcept {
  crc = static_cast<std::uint16_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 1U) != 0 ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408U) : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

std::uint16_t crc_accumulate(std::uint16_t crc, std::span<const std::uint8_t> bytes) noexcept {
  for (const std::uint8_t b : bytes) crc = crc_accumulate(crc, b);
  return crc;
}

}  // namespace edgepose::codec::mavlink
