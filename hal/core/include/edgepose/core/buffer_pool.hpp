// SPDX-License-Identifier: Apache-2.0
/// BufferPool: a fixed set of equally sized byte buffers, allocated once at configure time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>

#include "edgepose/core/result.hpp"

namespace edgepose::core {

/// Sources lend their consumers buffers from a pool: acquire() hands one out, release() returns
/// it. configure() is the only allocating call. acquire/release are thread-safe (a producer
/// thread may acquire while the consumer releases) and never allocate.
class BufferPool {
 public:
  static constexpr std::size_t kMaxBuffers = 64;

  /// Allocates `count` buffers of `bytes_each` bytes, 64-byte aligned.
  /// Errors: invalid_argument (count 0 or > kMaxBuffers, bytes_each 0).
  Status configure(std::size_t count, std::size_t bytes_each);

  /// Takes a free buffer. Errors: invalid_state (not configured), busy (all buffers lent).
  Result<std::uint32_t> acquire() noexcept;

  /// Returns a lent buffer. Errors: invalid_argument (unknown id or not lent: double release).
  Status release(std::uint32_t id) noexcept;

  std::span<std::byte> buffer(std::uint32_t id) noexcept;
  std::span<const std::byte> buffer(std::uint32_t id) const noexcept;

  std::size_t count() const noexcept { return count_; }
  std::size_t bytes_each() const noexcept { return bytes_each_; }
  std::size_t in_use() const noexcept;

 private:
  struct AlignedDelete {
    void operator()(std::byte* p) const noexcept;
  };
  std::unique_ptr<std::byte[], AlignedDelete> storage_;
  std::size_t count_ = 0;
  std::size_t bytes_each_ = 0;
  std::uint64_t lent_mask_ = 0;  // bit i set: buffer i is with a consumer
  mutable std::mutex mutex_;
};

}  // namespace edgepose::core
