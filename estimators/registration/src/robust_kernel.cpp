// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/registration/robust_kernel.hpp"

namespace edgepose::est {

std::string_view to_string(RobustKernel k) noexcept {
  switch (k) {
    case RobustKernel::none: return "none";
    case RobustKernel::huber: return "huber";
    case RobustKernel::cauchy: return "cauchy";
    case RobustKernel::geman_mcclure: return "geman_mcclure";
  }
  return "unknown";
}

std::optional<RobustKernel> parse_robust_kernel(std::string_view name) noexcept {
  for (auto k : {RobustKernel::none, RobustKernel::huber, RobustKernel::cauchy, RobustKernel::geman_mcclure}) {
    if (to_string(k) == name) return k;
  }
  return std::nullopt;
}

}  // namespace edgepose::est
