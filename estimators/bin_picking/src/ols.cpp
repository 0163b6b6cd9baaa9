// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/bin_picking/ols.hpp"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <numbers>

#include "edgepose/est/bin_picking/distributions.hpp"

namespace edgepose::est::binpick {

core::Result<OlsFit> fit_ols(const Eigen::VectorXd& y, const Eigen::MatrixXd& regressors,
                             const std::vector<std::string>* names) {
  constexpr const char* kWhere = "ols";
  const Eigen::Index n = y.size();
  const Eigen::Index k = regressors.cols() + 1;
  if (regressors.rows() != n) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "%ld targets but %ld regressor rows",
                                       static_cast<long>(n), static_cast<long>(regressors.rows())));
  }
  if (n <= k) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "%ld observations for %ld parameters: need more rows than parameters",
                                       static_cast<long>(n), static_cast<long>(k)));
  }
  if (!y.allFinite() || !regressors.allFinite()) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "a value is NaN or infinite"));
  }
  const double mean = y.mean();
  const double centered_tss = (y.array() - mean).square().sum();
  if (!(centered_tss > 0.0)) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "the target is constant"));
  }

  // Design [1 | X], columns scaled to unit norm (D^-1), so the rank test is unit-free.
  Eigen::MatrixXd design(n, k);
  design.col(0).setOnes();
  design.rightCols(k - 1) = regressors;
  Eigen::VectorXd norms = design.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < k; ++j) {
    if (!(norms(j) > 0.0)) norms(j) = 1.0;  // an all-zero column: the QR below reports it
  }
  const Eigen::MatrixXd scaled = design * norms.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled.rows(), scaled.cols());
  qr.setThreshold(kOlsRankTolerance);
  qr.compute(scaled);
  if (qr.rank() < k) {
    // The columns pivoted past the rank are the dependent ones; name the first.
    const Eigen::Index j = qr.colsPermutation().indices()(qr.rank());
    if (j == 0) {
      return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                         "rank-deficient design: the intercept is a combination of the regressors"));
    }
    const std::string name = names && static_cast<Eigen::Index>(names->size()) == k - 1
                                 ? (*names)[static_cast<std::size_t>(j - 1)]
                                 : "column " + std::to_string(j);
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "rank-deficient design: '%s' is (nearly) a linear combination of the "
                                       "intercept and the other columns",
                                       name.c_str()));
  }

  OlsFit fit;
  fit.n = static_cast<std::size_t>(n);
  fit.k = static_cast<std::size_t>(k);
  fit.params = norms.cwiseInverse().asDiagonal() * qr.solve(y);
  fit.ssr = (y - design * fit.params).squaredNorm();

  // (X'X)^-1 = D^-1 P R^-1 R^-T P^T D^-1, with scaled = Q R P^T.
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(k, k).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::MatrixXd cov_permuted = R_inv * R_inv.transpose();
  const Eigen::MatrixXd cov_scaled = qr.colsPermutation() * cov_permuted * qr.colsPermutation().transpose();
  const Eigen::MatrixXd xtx_inv = norms.cwiseInverse().asDiagonal() * cov_scaled * norms.cwiseInverse().asDiagonal();

  const double nd = static_cast<double>(n);
  fit.df_resid = static_cast<double>(n - k);
  fit.df_model = static_cast<double>(k - 1);
  fit.scale = fit.ssr / fit.df_resid;
  fit.bse = (fit.scale * xtx_inv.diagonal().array()).sqrt().matrix();
  fit.tvalues = fit.params.cwiseQuotient(fit.bse);
  fit.pvalues.resize(k);
  for (Eigen::Index j = 0; j < k; ++j) fit.pvalues(j) = student_t_two_sided_p(fit.tvalues(j), fit.df_resid);

  fit.centered_tss = centered_tss;
  fit.ess = centered_tss - fit.ssr;
  fit.rsquared = 1.0 - fit.ssr / centered_tss;
  fit.rsquared_adj = 1.0 - (nd - 1.0) / fit.df_resid * (1.0 - fit.rsquared);
  if (k > 1) {
    fit.fvalue = (fit.ess / fit.df_model) / fit.scale;
    fit.f_pvalue = f_upper_tail(fit.fvalue, fit.df_model, fit.df_resid);
  } else {
    fit.fvalue = std::numeric_limits<double>::quiet_NaN();
    fit.f_pvalue = std::numeric_limits<double>::quiet_NaN();
  }
  fit.llf = -0.5 * nd * (std::log(2.0 * std::numbers::pi) + std::log(fit.ssr / nd) + 1.0);
  fit.aic = -2.0 * fit.llf + 2.0 * static_cast<double>(k);
  return fit;
}

}  // namespace edgepose::est::binpick
