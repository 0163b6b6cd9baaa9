// SPDX-License-Identifier: Apache-2.0
/// Whole-file reads into caller-owned buffers with open/fstat/read.
#include "edgepose/hal/replay/file_bytes.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

namespace edgepose::hal::replay {

namespace {

constexpr const char* kWhere = "file_bytes";

/// Closes the descriptor on every return path.
class FdGuard {
 public:
  explicit FdGuard(int fd) noexcept : fd_(fd) {}
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  ~FdGuard() { ::close(fd_); }

 private:
  int fd_;
};

}  // namespace

core::Result<std::size_t> read_file_into(const char* path, std::span<std::byte> buffer) noexcept {
  if (path == nullptr) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "(null path): no file to read"));
  }
  int fd = -1;
  do {
    fd = ::open(path, O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    const int err = errno;
    const core::Errc code = err == ENOENT || err == ENOTDIR ? core::Errc::not_found : core::Errc::io_error;
    return core::fail(core::make_sys_error(code, err, kWhere, "%s: cannot open", path));
  }
  const FdGuard guard(fd);

  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "%s: cannot stat", path));
  }
  // Regular files say their size up front; pipes and /proc files are found out by reading.
  if (S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > buffer.size()) {
    return core::fail(core::make_error(core::Errc::overflow, kWhere,
                                       "%s: file is %lld bytes, the buffer holds %zu (raise the board's capacity)",
                                       path, static_cast<long long>(info.st_size), buffer.size()));
  }

  std::size_t total = 0;
  while (true) {
    std::byte probe{};
    // Once the buffer is full, one more byte tells "exactly full" from "file grew past it".
    std::byte* dst = total < buffer.size() ? buffer.data() + total : &probe;
    const std::size_t want = total < buffer.size() ? buffer.size() - total : 1;
    const ssize_t n = ::read(fd, dst, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "%s: read failed after %zu bytes",
                                             path, total));
    }
    if (n == 0) break;
    if (dst == &probe) {
      return core::fail(core::make_error(core::Errc::overflow, kWhere,
                                         "%s: file is larger than the buffer's %zu bytes (raise the board's capacity)",
                                         path, buffer.size()));
    }
    total += static_cast<std::size_t>(n);
  }
  return total;
}

}  // namespace edgepose::hal::replay
