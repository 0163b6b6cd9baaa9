// SPDX-License-Identifier: Apache-2.0
/// A small DBC reader: messages (BO_), signals (SG_) and value tables (VAL_), and signal decoding.
///
/// Reads the subset of the Vector DBC format that describes classic CAN signals: start bit,
/// length, byte order (@1 little-endian "Intel", @0 big-endian "Motorola"), sign, factor,
/// offset, minimum, maximum and unit. Multiplexed signals and attributes are skipped. Used by
/// the codec tests to check the encoder against docs/edgepose.dbc, and by bus monitors.
/// Parsing allocates (load time); decoding does not.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::codec {

struct DbcSignal {
  std::string name;
  unsigned start_bit = 0;      ///< as written in the file (Motorola: the MSB, in DBC bit numbering)
  unsigned length = 0;         ///< 1..64
  bool little_endian = true;   ///< @1 (Intel); false for @0 (Motorola)
  bool is_signed = false;      ///< '-' (two's complement)
  double factor = 1;
  double offset = 0;
  double minimum = 0;
  double maximum = 0;
  std::string unit;
  std::vector<std::pair<std::int64_t, std::string>> values;  ///< VAL_ table, if any
};

struct DbcMessage {
  std::uint32_t id = 0;  ///< without the extended flag
  bool extended = false; ///< bit 31 of the id in the file
  std::string name;
  unsigned dlc = 0;
  std::vector<DbcSignal> signals;

  /// The signal called `name`, or nullptr.
  const DbcSignal* signal(std::string_view name) const noexcept;
};

struct DbcFile {
  std::vector<DbcMessage> messages;
  /// The message with this id, or nullptr.
  const DbcMessage* message(std::uint32_t id, bool extended = false) const noexcept;
  const DbcMessage* message(std::string_view name) const noexcept;
};

/// Parses DBC text. Errors: corrupt_data (a BO_/SG_/VAL_ line that does not parse, an SG_
/// before any BO_, a signal that does not fit in 64 bits); the detail names the line number.
core::Result<DbcFile> parse_dbc(std::string_view text);
/// Reads and parses a file. Errors: not_found, io_error, plus parse_dbc's (detail: path:line).
core::Result<DbcFile> load_dbc(const std::string& path);

/// The signal's raw value (sign-extended when signed) from a frame's payload.
std::int64_t raw_value(const DbcSignal& signal, const std::array<std::uint8_t, 8>& data) noexcept;
/// raw * factor + offset.
double physical_value(const DbcSignal& signal, const std::array<std::uint8_t, 8>& data) noexcept;

}  // namespace edgepose::codec
