// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/modbus_words.hpp"

#include <array>
#include <bit>

namespace edgepose::codec {

namespace {
constexpr std::uint16_t swap_bytes(std::uint16_t r) noexcept { return static_cast<std::uint16_t>((r << 8) | (r >> 8)); }
constexpr std::array<std::string_view, 4> kNames = {"abcd", "cdab", "badc", "dcba"};
}  // namespace

void put_u32(std::uint32_t value, WordOrder order, std::span<std::uint16_t, 2> regs) noexcept {
  const auto hi = static_cast<std::uint16_t>(value >> 16);  // AB
  const auto lo = static_cast<std::uint16_t>(value);        // CD
  switch (order) {
    case WordOrder::abcd: regs[0] = hi; regs[1] = lo; break;
    case WordOrder::cdab: regs[0] = lo; regs[1] = hi; break;
    case WordOrder::badc: regs[0] = swap_bytes(hi); regs[1] = swap_bytes(lo); break;
    case WordOrder::dcba: regs[0] = swap_bytes(lo); regs[1] = swap_bytes(hi); break;
  }
}

std::uint32_t get_u32(std::span<const std::uint16_t, 2> regs, WordOrder order) noexcept {
  std::uint16_t hi = 0;
  std::uint16_t lo = 0;
  switch (order) {
    case WordOrder::abcd: hi = regs[0]; lo = regs[1]; break;
    case WordOrder::cdab: hi = regs[1]; lo = regs[0]; break;
    case WordOrder::badc: hi = swap_bytes(regs[0]); lo = swap_bytes(regs[1]); break;
    case WordOrder::dcba: hi = swap_bytes(regs[1]); lo = swap_bytes(regs[0]); break;
  }
  return (std::uint32_t{hi} << 16) | lo;
}

void put_f32(float value, WordOrder order, std::span<std::uint16_t, 2> regs) noexcept {
  put_u32(std::bit_cast<std::uint32_t>(value), order, regs);
}

float get_f32(std::span<const std::uint16_t, 2> regs, WordOrder order) noexcept {
  return std::bit_cast<float>(get_u32(regs, order));
}

std::string_view to_string(WordOrder order) noexcept { return kNames[static_cast<std::size_t>(order)]; }

std::optional<WordOrder> parse_word_order(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<WordOrder>(i);
  }
  return std::nullopt;
}

}  // namespace edgepose::codec
