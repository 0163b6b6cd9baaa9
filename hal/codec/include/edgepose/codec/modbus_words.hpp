// SPDX-License-Identifier: Apache-2.0
/// 32-bit values in two 16-bit Modbus registers, in the four word/byte orders PLCs use.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace edgepose::codec {

/// Bytes A B C D of a 32-bit value, A most significant, as they land in registers r0 r1
/// (each register is sent high byte first on the wire, Modbus spec 4.2):
///   abcd: r0 = AB, r1 = CD (big-endian, "high word first")
///   cdab: r0 = CD, r1 = AB (word swap; mbpoll's default float, many PLCs)
///   badc: r0 = BA, r1 = DC (byte swap inside each word)
///   dcba: r0 = DC, r1 = BA (little-endian)
/// libmodbus 3.1.6's modbus_set_float_* are wrong (PLATFORM.md); these are our own.
enum class WordOrder : std::uint8_t { abcd = 0, cdab = 1, badc = 2, dcba = 3 };

void put_u32(std::uint32_t value, WordOrder order, std::span<std::uint16_t, 2> regs) noexcept;
std::uint32_t get_u32(std::span<const std::uint16_t, 2> regs, WordOrder order) noexcept;
void put_f32(float value, WordOrder order, std::span<std::uint16_t, 2> regs) noexcept;
float get_f32(std::span<const std::uint16_t, 2> regs, WordOrder order) noexcept;

std::string_view to_string(WordOrder order) noexcept;
/// "abcd" | "cdab" | "badc" | "dcba" (case as printed by to_string).
std::optional<WordOrder> parse_word_order(std::string_view name) noexcept;

}  // namespace edgepose::codec
