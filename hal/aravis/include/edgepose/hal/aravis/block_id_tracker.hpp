// SPDX-License-Identifier: Apache-2.0
/// BlockIdTracker: counts frames lost between GigE Vision stream block ids, 16-bit wrap included.
#pragma once

#include <cstdint>

namespace edgepose::hal::aravis {

/// GigE Vision 1.x GVSP block ids are 16 bits and 0 is not a valid id, so after 65535 comes 1
/// (the GVSP header's block_id field, GigE Vision 1.2/2.0 standard). GigE Vision 2.x
/// extended ids are 64 bits and do not wrap in practice. A frame that never arrived leaves a
/// gap in the ids; that gap is what observe() returns.
class BlockIdTracker {
 public:
  enum class Width : std::uint8_t { bits16, bits64 };

  explicit BlockIdTracker(Width width = Width::bits16) noexcept : width_(width) {}

  /// Feeds the id of the next buffer the stream produced (complete or not) and returns how
  /// many ids were skipped since the previous one. The first id after reset() returns 0. An id
  /// equal to the previous one, or one that jumps back more than half the id range (a camera
  /// that restarted), returns 0 and counts as a resync instead of a huge drop.
  std::uint64_t observe(std::uint64_t block_id) noexcept;

  /// Forgets the previous id (after a reconnect the camera counts from 1 again).
  void reset() noexcept { have_previous_ = false; }

  std::uint64_t resyncs() const noexcept { return resyncs_; }

 private:
  Width width_;
  bool have_previous_ = false;
  std::uint64_t previous_ = 0;
  std::uint64_t resyncs_ = 0;
};

}  // namespace edgepose::hal::aravis
