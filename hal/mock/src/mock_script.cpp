// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_script.hpp"

#include <algorithm>

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

MockScript MockScript::samples(std::size_t n, bool loop) {
  std::vector<MockStep> steps(n);
  for (std::size_t i = 0; i < n; ++i) steps[i] = {MockStepKind::sample, i};
  return MockScript(std::move(steps), loop);
}

core::Result<std::size_t> MockScript::play(SourceStats& stats, const char* where) noexcept {
  if (position_ == steps_.size()) {
    if (!loop_ || steps_.empty()) return fail(make_error(Errc::end_of_stream, where, "script ended"));
    position_ = 0;
  }
  const MockStep step = steps_[position_++];
  switch (step.kind) {
    case MockStepKind::sample: return step.sample;
    case MockStepKind::timeout:
      ++stats.timeouts;
      return fail(make_error(Errc::timeout, where, "scripted timeout"));
    case MockStepKind::disconnect:
      ++stats.disconnects;
      disconnected_ = true;
      return fail(make_error(Errc::disconnected, where, "scripted disconnect"));
    case MockStepKind::corrupt:
      ++stats.corrupt;
      return fail(make_error(Errc::corrupt_data, where, "scripted corrupt sample"));
  }
  return fail(make_error(Errc::invalid_state, where, "unknown step"));
}

core::Result<MockScript::Turn> MockScript::begin(core::BufferPool& pool, SourceStats& stats, const char* where) noexcept {
  auto id = pool.acquire();
  if (!id) {
    ++stats.busy;
    return fail(id.error());
  }
  auto sample = play(stats, where);
  if (!sample) {
    (void)pool.release(*id);
    return fail(sample.error());
  }
  return Turn{*id, *sample};
}

void MockScript::delivered(SourceStats& stats) noexcept {
  ++stats.delivered;
  if (disconnected_) {
    ++stats.reconnects;
    disconnected_ = false;
  }
}

std::size_t MockScript::max_sample() const noexcept {
  std::size_t m = 0;
  for (const MockStep& s : steps_) {
    if (s.kind == MockStepKind::sample) m = std::max(m, s.sample);
  }
  return m;
}

}  // namespace edgepose::hal::mock
