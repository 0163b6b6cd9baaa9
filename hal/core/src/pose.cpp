// SPDX-License-Identifier: Apache-2.0
#include "edgepose/core/pose.hpp"

#include <algorithm>

namespace edgepose::core {

std::string_view to_string(PoseStatus status) noexcept {
  switch (status) {
    case PoseStatus::ok: return "ok";
    case PoseStatus::no_target: return "no_target";
    case PoseStatus::degenerate: return "degenerate";
    case PoseStatus::lost: return "lost";
    case PoseStatus::fault: return "fault";
  }
  return "unknown";
}

FrameName::FrameName(std::string_view name) noexcept {
  const std::size_t n = std::min(name.size(), kCapacity);
  std::copy_n(name.data(), n, chars_.data());
  chars_[n] = '\0';
}

std::string_view FrameName::view() const noexcept {
  return {chars_.data(), static_cast<std::size_t>(std::find(chars_.begin(), chars_.end(), '\0') - chars_.begin())};
}

}  // namespace edgepose::core
