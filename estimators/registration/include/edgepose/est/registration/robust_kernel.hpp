// SPDX-License-Identifier: Apache-2.0
/// Robust kernels as IRLS weights w(r) = rho'(r) / r (Zhang 1997, "Parameter estimation
/// techniques", Table 1), so one Gauss-Newton loop serves every kernel.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

namespace edgepose::est {

enum class RobustKernel : std::uint8_t { none, huber, cauchy, geman_mcclure };

std::string_view to_string(RobustKernel k) noexcept;
std::optional<RobustKernel> parse_robust_kernel(std::string_view name) noexcept;

/// Weight of a residual of norm r for kernel scale k (same units as r).
inline double robust_weight(RobustKernel kernel, double r, double k) noexcept {
  switch (kernel) {
    case RobustKernel::none: return 1.0;
    case RobustKernel::huber: return r <= k ? 1.0 : k / r;
    case RobustKernel::cauchy: return 1.0 / (1.0 + (r * r) / (k * k));
    case RobustKernel::geman_mcclure: {
      // rho = (r^2 / 2) / (k + r^2), as KISS-ICP writes it (Eq. 7): w = k^2 / (k + r^2)^2.
      const double d = k + r * r;
      return (k * k) / (d * d);
    }
  }
  return 1.0;
}

}  // namespace edgepose::est
