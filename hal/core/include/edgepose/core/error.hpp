// SPDX-License-Identifier: Apache-2.0
/// Non-allocating error vocabulary: Errc codes and the Error value every Result carries.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace edgepose::core {

/// What went wrong, independent of the vendor library that reported it.
enum class Errc : std::uint8_t {
  ok = 0,
  invalid_argument,  ///< a caller passed a value outside the documented range
  invalid_config,    ///< a board/config field is missing, of the wrong type or out of range
  invalid_state,     ///< lifecycle misuse: acquire before start, configure while running
  not_found,         ///< a file, device or key does not exist
  io_error,          ///< read/write/socket failure; sys_errno holds errno
  truncated,         ///< input ended before the format said it would
  corrupt_data,      ///< input is present but malformed (bad header, bad checksum)
  unsupported,       ///< valid input this build cannot handle (format, backend not built)
  timeout,           ///< nothing arrived within the caller's deadline
  disconnected,      ///< the device or peer went away
  overflow,          ///< a fixed capacity was exceeded; the excess was dropped and counted
  end_of_stream,     ///< a replay source has no more data
  busy,              ///< every buffer is held by the consumer
};

/// Stable lower-case name of a code, for logs and JSON ("truncated", "timeout", ...).
std::string_view to_string(Errc code) noexcept;

/// An error value that never allocates: a code, the errno if any, the static place it came
/// from, and a short formatted detail (file and field names, expected form) in a fixed buffer.
/// The detail is what CLI tools print as their one-line message.
struct Error {
  static constexpr std::size_t kDetailCapacity = 200;

  Errc code = Errc::ok;
  int sys_errno = 0;
  const char* where = "";                     ///< static string: "pcd_reader", "board.yaml"
  std::array<char, kDetailCapacity> detail{};  ///< NUL-terminated, truncated if longer

  /// The detail as a view (empty when none was given).
  std::string_view message() const noexcept;
};

/// Builds an Error; `fmt` is printf-style and formats into the fixed detail buffer.
[[gnu::format(printf, 3, 4)]] Error make_error(Errc code, const char* where, const char* fmt,
                                               ...) noexcept;

/// Same, with errno captured (strerror text is appended to the detail).
[[gnu::format(printf, 4, 5)]] Error make_sys_error(Errc code, int sys_errno, const char* where,
                                                   const char* fmt, ...) noexcept;

/// Formats "detail [code in where]" into `out` (never allocates); returns the written view.
std::string_view format_error(const Error& error, char* out, std::size_t size) noexcept;

}  // namespace edgepose::core
