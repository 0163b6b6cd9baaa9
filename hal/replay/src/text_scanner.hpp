// SPDX-License-Identifier: Apache-2.0
/// Line and token reader over text already in memory (file headers, ASCII data); no copies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace edgepose::hal::replay::detail {

/// Reads a byte buffer as text, either line by line or as a whitespace-separated token
/// stream, remembering the byte offset (where binary data starts) and the line number
/// (for error messages).
class TextScanner {
 public:
  explicit TextScanner(std::span<const std::byte> bytes, std::size_t offset = 0) noexcept;

  /// The next line without its '\n' or "\r\n"; false at the end of the buffer.
  bool next_line(std::string_view& line) noexcept;

  /// The next token, crossing line ends; false when only whitespace remains.
  bool next_token(std::string_view& token) noexcept;

  /// Bytes consumed so far: after next_line, the offset of the following line.
  std::size_t offset() const noexcept { return pos_; }

  /// 1-based number of the line that the last line or token came from.
  std::size_t line_number() const noexcept { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
  bool at_line_start_ = true;  ///< the next character begins a new line
};

/// Splits one line into whitespace-separated tokens.
class LineTokens {
 public:
  explicit LineTokens(std::string_view line) noexcept : rest_(line) {}

  /// The next token; false when none is left.
  bool next(std::string_view& token) noexcept;

  /// Everything after the current token, leading whitespace removed (for free text).
  std::string_view rest() const noexcept;

 private:
  std::string_view rest_;
};

/// Parses a whole token as a decimal number ("1.5", "-2e-3", "+7", "nan", "inf").
bool parse_double(std::string_view token, double& value) noexcept;

/// Parses a whole token as a non-negative decimal integer.
bool parse_uint(std::string_view token, std::uint64_t& value) noexcept;

}  // namespace edgepose::hal::replay::detail
