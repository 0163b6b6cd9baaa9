// SPDX-License-Identifier: Apache-2.0
/// Tail probabilities of Student's t and Fisher's F, through the regularized incomplete beta function.
#pragma once

namespace edgepose::est::binpick {

/// I_x(a, b), the regularized incomplete beta function (DLMF 8.17.2), for a, b > 0 and
/// 0 <= x <= 1. `one_minus_x` is 1 - x, passed separately so callers that know it exactly
/// (t^2 / (df + t^2)) keep its precision. Evaluated by the continued fraction DLMF 8.17.22 with
/// the modified Lentz method (Numerical Recipes 3rd ed., 6.4, betacf), on whichever side of the
/// symmetry I_x(a, b) = 1 - I_{1-x}(b, a) (DLMF 8.17.4) converges fast. NaN outside the domain.
double regularized_incomplete_beta(double a, double b, double x, double one_minus_x) noexcept;

/// Two-sided p-value of a t statistic with `df` degrees of freedom: P(|T| >= |t|)
/// = I_{df/(df+t^2)}(df/2, 1/2) (Numerical Recipes 6.14.11). NaN for df <= 0 or a NaN t.
double student_t_two_sided_p(double t, double df) noexcept;

/// Upper tail of the F distribution: P(F >= f) = I_{d2/(d2+d1 f)}(d2/2, d1/2) (NR 6.14.13 / DLMF 8.17
/// with the F change of variable). NaN for d1 <= 0, d2 <= 0 or a NaN f; 1 for f <= 0.
double f_upper_tail(double f, double d1, double d2) noexcept;

}  // namespace edgepose::est::binpick
