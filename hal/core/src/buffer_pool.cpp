// SPDX-License-Identifier: Apache-2.0
#include "edgepose/core/buffer_pool.hpp"

#include <bit>

namespace edgepose::core {

namespace {
constexpr std::size_t kAlign = 64;
std::size_t round_up(std::size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }
}  // namespace

void BufferPool::AlignedDelete::operator()(std::byte* p) const noexcept {
  ::operator delete[](p, std::align_val_t{kAlign});
}

Status BufferPool::configure(std::size_t count, std::size_t bytes_each) {
  if (count == 0 || count > kMaxBuffers) {
    return fail(make_error(Errc::invalid_argument, "buffer_pool",
                           "buffer count %zu outside 1..%zu", count, kMaxBuffers));
  }
  if (bytes_each == 0) {
    return fail(make_error(Errc::invalid_argument, "buffer_pool", "buffer size must be > 0"));
  }
  std::lock_guard lock(mutex_);
  bytes_each_ = round_up(bytes_each);
  storage_.reset(static_cast<std::byte*>(::operator new[](bytes_each_ * count, std::align_val_t{kAlign})));
  count_ = count;
  lent_mask_ = 0;
  return {};
}

Result<std::uint32_t> BufferPool::acquire() noexcept {
  std::lock_guard lock(mutex_);
  if (count_ == 0) return fail(make_error(Errc::invalid_state, "buffer_pool", "not configured"));
  const std::uint64_t all = count_ == 64 ? ~0ULL : ((1ULL << count_) - 1);
  const std::uint64_t free_mask = all & ~lent_mask_;
  if (free_mask == 0) {
    return fail(make_error(Errc::busy, "buffer_pool", "all %zu buffers are lent", count_));
  }
  const auto id = static_cast<std::uint32_t>(std::countr_zero(free_mask));
  lent_mask_ |= 1ULL << id;
  return id;
}

Status BufferPool::release(std::uint32_t id) noexcept {
  std::lock_guard lock(mutex_);
  if (id >= count_ || (lent_mask_ & (1ULL << id)) == 0) {
    return fail(make_error(Errc::invalid_argument, "buffer_pool", "buffer %u is not lent", id));
  }
  lent_mask_ &= ~(1ULL << id);
  return {};
}

std::span<std::byte> BufferPool::buffer(std::uint32_t id) noexcept {
  if (id >= count_) return {};
  return {storage_.get() + id * bytes_each_, bytes_each_};
}

std::span<const std::byte> BufferPool::buffer(std::uint32_t id) const noexcept {
  if (id >= count_) return {};
  return {storage_.get() + id * bytes_each_, bytes_each_};
}

std::size_t BufferPool::in_use() const noexcept {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::popcount(lent_mask_));
}

}  // namespace edgepose::core
