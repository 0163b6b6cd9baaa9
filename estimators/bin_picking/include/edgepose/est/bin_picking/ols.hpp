// SPDX-License-Identifier: Apache-2.0
/// Ordinary least squares with an intercept, reported the way statsmodels' OLS reports it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::est::binpick {

/// One OLS fit y = b0 + X b + e. Index 0 of every vector is the intercept ("const"), index j
/// the j-th regressor column. Definitions follow statsmodels' RegressionResults (0.13):
///   df_resid = n - k, df_model = k - 1 (k parameters incl. the constant),
///   scale = ssr / df_resid, bse = sqrt(diag(scale (X'X)^-1)), t = params / bse,
///   p = 2 P(T_{df_resid} >= |t|), R^2 = 1 - ssr / centered_tss,
///   adj R^2 = 1 - (n - 1) / df_resid (1 - R^2), F = (ess / df_model) / (ssr / df_resid),
///   llf = -n/2 (log(2 pi) + log(ssr / n) + 1), aic = -2 llf + 2 k.
struct OlsFit {
  std::size_t n = 0;  ///< observations
  std::size_t k = 0;  ///< parameters, intercept included
  Eigen::VectorXd params, bse, tvalues, pvalues;
  double ssr = 0, centered_tss = 0, ess = 0, scale = 0;
  double df_model = 0, df_resid = 0;
  double rsquared = 0, rsquared_adj = 0;
  double fvalue = 0, f_pvalue = 0;  ///< NaN for the intercept-only model (df_model = 0), as statsmodels
  double llf = 0, aic = 0;
};

/// Relative pivot below which a design column counts as a linear combination of the others:
/// the design's columns are scaled to unit norm first, so the test does not depend on units.
inline constexpr double kOlsRankTolerance = 1e-10;

/// Fits `y` on an intercept plus the columns of `regressors` (n x p, p may be 0) by a
/// column-pivoting Householder QR of the unit-norm-scaled design (Eigen ColPivHouseholderQR).
/// `names` (optional, p entries) name the columns in error messages.
/// Errors: invalid_argument (sizes differ, a value is not finite, n <= k so no residual degree
/// of freedom, a constant target, or a rank-deficient design: a column that is a linear
/// combination of the intercept and the others, named in the detail).
core::Result<OlsFit> fit_ols(const Eigen::VectorXd& y, const Eigen::MatrixXd& regressors,
                             const std::vector<std::string>* names = nullptr);

}  // namespace edgepose::est::binpick
