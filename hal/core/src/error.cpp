// SPDX-License-Identifier: Apache-2.0
#include "edgepose/core/error.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace edgepose::core {

std::string_view to_string(Errc code) noexcept {
  switch (code) {
    case Errc::ok: return "ok";
    case Errc::invalid_argument: return "invalid_argument";
    case Errc::invalid_config: return "invalid_config";
    case Errc::invalid_state: return "invalid_state";
    case Errc::not_found: return "not_found";
    case Errc::io_error: return "io_error";
    case Errc::truncated: return "truncated";
    case Errc::corrupt_data: return "corrupt_data";
    case Errc::unsupported: return "unsupported";
    case Errc::timeout: return "timeout";
    case Errc::disconnected: return "disconnected";
    case Errc::overflow: return "overflow";
    case Errc::end_of_stream: return "end_of_stream";
    case Errc::busy: return "busy";
  }
  return "unknown";
}

std::string_view Error::message() const noexcept { return {detail.data(), std::strlen(detail.data())}; }

namespace {
void format_detail(Error& error, const char* fmt, va_list args) noexcept {
  std::vsnprintf(error.detail.data(), error.detail.size(), fmt, args);
}
}  // namespace

Error make_error(Errc code, const char* where, const char* fmt, ...) noexcept {
  Error error;
  error.code = code;
  error.where = where;
  va_list args;
  va_start(args, fmt);
  format_detail(error, fmt, args);
  va_end(args);
  return error;
}

Error make_sys_error(Errc code, int sys_errno, const char* where, const char* fmt, ...) noexcept {
  Error error;
  error.code = code;
  error.sys_errno = sys_errno;
  error.where = where;
  va_list args;
  va_start(args, fmt);
  format_detail(error, fmt, args);
  va_end(args);
  const std::size_t used = std::strlen(error.detail.data());
  if (sys_errno != 0 && used + 3 < error.detail.size()) {
    char buf[96];
    // strerror_r (GNU variant) may return a static string instead of filling buf.
    const char* text = strerror_r(sys_errno, buf, sizeof buf);
    std::snprintf(error.detail.data() + used, error.detail.size() - used, ": %s", text);
  }
  return error;
}

std::string_view format_error(const Error& error, char* out, std::size_t size) noexcept {
  if (size == 0) return {};
  const int n = std::snprintf(out, size, "%s [%s in %s]", error.detail.data(),
                              to_string(error.code).data(), error.where);
  const std::size_t len = n < 0 ? 0 : (static_cast<std::size_t>(n) < size ? static_cast<std::size_t>(n) : size - 1);
  return {out, len};
}

}  // namespace edgepose::core
