// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/bin_picking/distributions.hpp"

#include <cmath>
#include <limits>

namespace edgepose::est::binpick {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction for I_x(a, b) (DLMF 8.17.22), modified Lentz (NR 5.2, 6.4 betacf): the
// even and odd coefficients d_{2m}, d_{2m+1} of DLMF 8.17.22, evaluated as 1/(1+ d1/(1+ d2/...)).
double beta_continued_fraction(double a, double b, double x) noexcept {
  constexpr int kMaxIterations = 10000;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kTiny = std::numeric_limits<double>::min() / kEps;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));  // d_{2m}
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));  // d_{2m+1}
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) <= kEps) return h;
  }
  return kNaN;  // did not converge (not reached for the arguments the t and F tails pass)
}

// x^a (1-x)^b / (a B(a, b)), the prefactor of DLMF 8.17.22, in logs to stay finite.
double beta_prefactor(double a, double b, double x, double one_minus_x) noexcept {
  const double log_beta = std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  return std::exp(a * std::log(x) + b * std::log(one_minus_x) - log_beta) / a;
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x, double one_minus_x) noexcept {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0) || !(one_minus_x >= 0.0) || !(one_minus_x <= 1.0)) {
    return kNaN;
  }
  if (x == 0.0) return 0.0;
  if (one_minus_x == 0.0) return 1.0;
  // The fraction converges fast for x < (a+1)/(a+b+2) (NR 6.4); otherwise use the symmetry.
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return beta_prefactor(a, b, x, one_minus_x) * beta_continued_fraction(a, b, x);
  }
  return 1.0 - beta_prefactor(b, a, one_minus_x, x) * beta_continued_fraction(b, a, one_minus_x);
}

double student_t_two_sided_p(double t, double df) noexcept {
  if (!(df > 0.0) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  const double t2 = t * t;
  return regularized_incomplete_beta(0.5 * df, 0.5, df / (df + t2), t2 / (df + t2));
}

double f_upper_tail(double f, double d1, double d2) noexcept {
  if (!(d1 > 0.0) || !(d2 > 0.0) || std::isnan(f)) return kNaN;
  if (f <= 0.0) return 1.0;
  if (std::isinf(f)) return 0.0;
  const double denom = d2 + d1 * f;
  return regularized_incomplete_beta(0.5 * d2, 0.5 * d1, d2 / denom, d1 * f / denom);
}

}  // namespace edgepose::est::binpick
