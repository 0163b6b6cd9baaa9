// SPDX-License-Identifier: Apache-2.0
#include "replay_sample.hpp"

namespace edgepose::hal::replay {

core::Result<ReplaySample> ReplaySample::begin(core::BufferPool& pool, ReplayPacer& pacer, SourceStats& stats,
                                               std::int64_t timeout_ns) noexcept {
  auto id = pool.acquire();
  if (!id) {
    ++stats.busy;
    return core::fail(id.error());
  }
  ReplaySample sample(pool, stats, *id);
  if (auto waited = pacer.wait(timeout_ns); !waited) {
    ++stats.timeouts;
    return core::fail(waited.error());  // `sample` returns the buffer on the way out
  }
  return sample;
}

ReplaySample::~ReplaySample() {
  if (!kept_) (void)pool_->release(id_);
}

std::uint32_t ReplaySample::keep() noexcept {
  kept_ = true;
  ++stats_->delivered;
  return id_;
}

tl::unexpected<core::Error> ReplaySample::reject(const core::Error& error, core::Error& last_error) noexcept {
  ++stats_->corrupt;
  last_error = error;
  return core::fail(error);
}

}  // namespace edgepose::hal::replay
