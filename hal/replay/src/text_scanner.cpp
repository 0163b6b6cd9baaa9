// SPDX-License-Identifier: Apache-2.0
/// Line and token reader over text in memory (see text_scanner.hpp).
#include "text_scanner.hpp"

#include <charconv>
#include <system_error>

namespace edgepose::hal::replay::detail {

namespace {
constexpr bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
}  // namespace

TextScanner::TextScanner(std::span<const std::byte> bytes, std::size_t offset) noexcept
    : text_(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
      pos_(offset < bytes.size() ? offset : bytes.size()) {}

bool TextScanner::next_line(std::string_view& line) noexcept {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++line_;
  at_line_start_ = true;
  return true;
}

bool TextScanner::next_token(std::string_view& token) noexcept {
  while (pos_ < text_.size() && is_space(text_[pos_])) {
    if (at_line_start_) {
      ++line_;
      at_line_start_ = false;
    }
    if (text_[pos_] == '\n') at_line_start_ = true;
    ++pos_;
  }
  if (pos_ >= text_.size()) return false;
  if (at_line_start_) {
    ++line_;
    at_line_start_ = false;
  }
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  token = text_.substr(start, pos_ - start);
  return true;
}

bool LineTokens::next(std::string_view& token) noexcept {
  std::size_t i = 0;
  while (i < rest_.size() && is_space(rest_[i])) ++i;
  if (i == rest_.size()) {
    rest_ = {};
    return false;
  }
  std::size_t j = i;
  while (j < rest_.size() && !is_space(rest_[j])) ++j;
  token = rest_.substr(i, j - i);
  rest_.remove_prefix(j);
  return true;
}

std::string_view LineTokens::rest() const noexcept {
  std::size_t i = 0;
  while (i < rest_.size() && is_space(rest_[i])) ++i;
  return rest_.substr(i);
}

bool parse_double(std::string_view token, double& value) noexcept {
  // from_chars rejects a leading '+', which some writers emit for positive values.
  if (token.size() > 1 && token.front() == '+' && token[1] != '-') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc{} && ptr == end;
}

bool parse_uint(std::string_view token, std::uint64_t& value) noexcept {
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc{} && ptr == end;
}

}  // namespace edgepose::hal::replay::detail
