// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/voxel_hash_index.hpp"

#include <bit>

namespace edgepose::est {

VoxelHashIndex::VoxelHashIndex(std::size_t max_entries) : max_entries_(max_entries) {
  const std::size_t table = std::bit_ceil(std::max<std::size_t>(16, 2 * max_entries));
  table_.assign(table, Entry{VoxelKey::Zero(), kNone, 0});
  mask_ = table - 1;
}

void VoxelHashIndex::clear() noexcept {
  size_ = 0;
  if (++generation_ == 0) {  // wrapped after 4e9 clears: reset the stamps once
    for (Entry& e : table_) e.generation = 0;
    generation_ = 1;
  }
}

std::int32_t VoxelHashIndex::find(const VoxelKey& key) const noexcept {
  for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
    const Entry& e = table_[i];
    if (e.generation != generation_) return kNone;
    if (e.key == key) return e.slot;
  }
}

bool VoxelHashIndex::insert(const VoxelKey& key, std::int32_t slot) noexcept {
  if (size_ >= max_entries_) return false;
  for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
    Entry& e = table_[i];
    if (e.generation != generation_) {
      e = {key, slot, generation_};
      ++size_;
      return true;
    }
    if (e.key == key) return false;
  }
}

}  // namespace edgepose::est
