// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/voxel_hash_index.hpp"

#include <algorithm>
#include <bit>

namespace edgepose::est {

namespace {
// A table for n entries at a load of at most 0.5.
std::size_t table_size(std::size_t n) { return std::bit_ceil(std::max<std::size_t>(16, 2 * n)); }
}  // namespace

VoxelHashIndex::VoxelHashIndex(std::size_t max_entries) : max_entries_(max_entries), limit_(max_entries) {
  const std::size_t table = table_size(max_entries);
  table_.assign(table, Entry{0, kNone, 0});
  mask_ = table - 1;
}

void VoxelHashIndex::clear(std::size_t max_expected) noexcept {
  // Entries outside the probed part keep older generations: a later, larger clear() sees none.
  limit_ = std::min(max_entries_, max_expected);
  mask_ = std::min(table_.size(), table_size(limit_)) - 1;
  size_ = 0;
  if (++generation_ == 0) {  // wrapped after 4e9 clears: reset the stamps once
    for (Entry& e : table_) e.generation = 0;
    generation_ = 1;
  }
}

}  // namespace edgepose::est
