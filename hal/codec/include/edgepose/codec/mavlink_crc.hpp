// SPDX-License-Identifier: Apache-2.0
/// The checksum of MAVLink frames: CRC-16/MCRF4XX (MAVLink calls it "X.25"), and the CRC_EXTRA rule.
#pragma once

#include <cstdint>
#include <span>

namespace edgepose::codec::mavlink {

/// Seed of every MAVLink checksum (mavlink.io, "Packet Serialization", Checksum).
constexpr std::uint16_t kCrcSeed = 0xFFFF;

/// Folds `bytes` into a running CRC-16/MCRF4XX: reflected polynomial 0x1021 (0x8408), no final
/// XOR. Start from kCrcSeed. The catalogue check value of "123456789" is 0x6F91.
std::uint16_t crc_accumulate(std::uint16_t crc, std::span<const std::uint8_t> bytes) noexcept;
std::uint16_t crc_accumulate(std::uint16_t crc, std::uint8_t byte) noexcept;

/// The one-byte CRC_EXTRA seed from a finished CRC over a message's definition:
/// low byte XOR high byte (mavlink.io, "CRC_EXTRA Calculation").
constexpr std::uint8_t crc_extra_fold(std::uint16_t crc) noexcept {
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

}  // namespace edgepose::codec::mavlink
