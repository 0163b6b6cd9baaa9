// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/mock/mock_pose_sink.hpp"

namespace edgepose::hal::mock {

using core::Errc;
using core::fail;
using core::make_error;

core::Status MockPoseSink::on_configure() {
  recorded_.clear();
  recorded_.reserve(config_.capacity);
  return {};
}

void MockPoseSink::fail_next(std::size_t count, core::Errc code) noexcept {
  failures_left_ = count;
  failure_code_ = code;
}

core::Status MockPoseSink::on_publish(const core::PoseMsg& pose) noexcept {
  if (failures_left_ > 0) {
    --failures_left_;
    ++stats_.failed;
    return fail(make_error(failure_code_, "mock_sink", "injected failure"));
  }
  if (recorded_.size() == config_.capacity) {
    ++stats_.dropped;
    return fail(make_error(Errc::overflow, "mock_sink", "recorder full (%zu poses)", config_.capacity));
  }
  recorded_.push_back(pose);  // within the reserved capacity: no allocation
  ++stats_.published;
  return {};
}

}  // namespace edgepose::hal::mock
