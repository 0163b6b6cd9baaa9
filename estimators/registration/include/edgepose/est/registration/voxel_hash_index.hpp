// SPDX-License-Identifier: Apache-2.0
/// VoxelHashIndex: a fixed-capacity open-addressing map from integer voxel coordinates to a
/// slot number, cleared in O(1) by a generation counter. The spatial index of every grid here.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace edgepose::est {

using VoxelKey = Eigen::Vector3i;

/// floor(x) as an int, for x within int range. Baseline x86-64 (no SSE4.1) has no rounding
/// instruction and GCC's inline floor() takes a dozen; truncating and correcting is exact.
/// aarch64 and SSE4.1 round in one instruction.
inline int floor_to_int(double x) noexcept {
#if defined(__aarch64__) || defined(__SSE4_1__)
  return static_cast<int>(std::floor(x));
#else
  const int truncated = static_cast<int>(x);
  return truncated - (static_cast<double>(truncated) > x ? 1 : 0);
#endif
}

/// Integer voxel of a point for cells of 1 / inv_size metres.
inline VoxelKey voxel_of(const Eigen::Vector3d& p, double inv_size) noexcept {
  return {floor_to_int(p.x() * inv_size), floor_to_int(p.y() * inv_size), floor_to_int(p.z() * inv_size)};
}

/// How many points ahead a loop over a sweep prefetches their index entries: enough to
/// overlap a memory access (~100 ns) with the probes before it (~10 ns each).
inline constexpr std::size_t kPrefetchAhead = 8;

class VoxelHashIndex {
 public:
  static constexpr std::int32_t kNone = -1;

  /// Room for `max_entries`; the table is the next power of two >= 2x that (load <= 0.5).
  /// Allocates; the only allocating call.
  explicit VoxelHashIndex(std::size_t max_entries);

  /// Forgets every entry in O(1). With `max_expected`, the index holds at most that many
  /// entries until the next clear() and probes only the first 2x of its table (rounded up to a
  /// power of two): a sweep of 12k points then hashes into 0.6 MB, which stays in cache, not
  /// into the 5 MB sized for the largest sweep.
  void clear(std::size_t max_expected) noexcept;
  void clear() noexcept { clear(max_entries_); }
  /// The slot stored for `key`, or kNone.
  std::int32_t find(const VoxelKey& key) const noexcept;
  /// Asks the cache for the entry `key` would start probing at, ahead of its find() or
  /// insert(): a probe of a table larger than the cache otherwise waits on memory.
  void prefetch(const VoxelKey& key) const noexcept { __builtin_prefetch(&table_[hash(key) & mask_]); }
  /// Stores `slot` for a new key. Returns false when the key exists already or the index is
  /// full (limit() reached): the caller counts the drop.
  bool insert(const VoxelKey& key, std::int32_t slot) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::size_t max_entries() const noexcept { return max_entries_; }
  /// What insert() accepts until the next clear(): min(max_entries, max_expected).
  std::size_t limit() const noexcept { return limit_; }

 private:
  // Teschner et al. 2003 spatial hash: xor of coordinates times large primes.
  static std::size_t hash(const VoxelKey& k) noexcept {
    return (static_cast<std::size_t>(static_cast<std::uint32_t>(k.x())) * 73856093U) ^
           (static_cast<std::size_t>(static_cast<std::uint32_t>(k.y())) * 19349669U) ^
           (static_cast<std::size_t>(static_cast<std::uint32_t>(k.z())) * 83492791U);
  }

  // The key in 64 bits, 21 per axis: coordinates count modulo 2^21 (+-1M voxels, +-157 km at
  // 0.15 m). An entry is then 16 bytes, four to a cache line, and a probe compares once.
  static std::uint64_t pack(const VoxelKey& k) noexcept {
    constexpr std::uint64_t m = (std::uint64_t{1} << 21) - 1;
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x())) & m) |
           ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y())) & m) << 21) |
           ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z())) & m) << 42);
  }

  struct Entry {
    std::uint64_t key;
    std::int32_t slot;
    std::uint32_t generation;  // valid only when equal to generation_
  };
  std::vector<Entry> table_;
  std::size_t mask_ = 0;
  std::size_t max_entries_ = 0;
  std::size_t limit_ = 0;
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

// Inline: the probe loops of every grid's hot path.
inline std::int32_t VoxelHashIndex::find(const VoxelKey& key) const noexcept {
  const std::uint64_t packed = pack(key);
  for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
    const Entry& e = table_[i];
    if (e.generation != generation_) return kNone;
    if (e.key == packed) return e.slot;
  }
}

inline bool VoxelHashIndex::insert(const VoxelKey& key, std::int32_t slot) noexcept {
  if (size_ >= limit_) return false;
  const std::uint64_t packed = pack(key);
  for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
    Entry& e = table_[i];
    if (e.generation != generation_) {
      e = {packed, slot, generation_};
      ++size_;
      return true;
    }
    if (e.key == packed) return false;
  }
}

/// The voxels of a run of points for a loop that probes an index with each in turn: every
/// voxel is found once, kPrefetchAhead points before the loop wants it, and its index entry
/// prefetched then.
class PrefetchedVoxels {
 public:
  PrefetchedVoxels(std::span<const Eigen::Vector3d> points, double inv_size, const VoxelHashIndex& index) noexcept
      : points_(points), inv_size_(inv_size), index_(index) {
    ahead_.fill(VoxelKey::Zero());
    for (std::size_t i = 0; i < std::min(points.size(), kPrefetchAhead); ++i) find(i);
  }
  /// The voxel of point i; for i = 0, 1, 2, ... in order.
  VoxelKey next(std::size_t i) noexcept {
    const VoxelKey key = ahead_[i % kPrefetchAhead];
    if (i + kPrefetchAhead < points_.size()) find(i + kPrefetchAhead);
    return key;
  }

 private:
  void find(std::size_t i) noexcept {
    VoxelKey& k = ahead_[i % kPrefetchAhead];
    k = voxel_of(points_[i], inv_size_);
    index_.prefetch(k);
  }
  std::span<const Eigen::Vector3d> points_;
  double inv_size_;
  const VoxelHashIndex& index_;
  std::array<VoxelKey, kPrefetchAhead> ahead_;
};

}  // namespace edgepose::est
