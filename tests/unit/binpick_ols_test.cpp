// SPDX-License-Identifier: Apache-2.0
// OLS and its t/F tails on data small enough to check by hand; every expected value below is
// derived in the comment beside it, not taken from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "edgepose/est/bin_picking/distributions.hpp"
#include "edgepose/est/bin_picking/ols.hpp"

namespace edgepose::est::binpick {
namespace {

// --- distributions: closed forms of the t and F tails for small degrees of freedom ---

TEST(BinpickDistributions, IncompleteBetaClosedForms) {
  // DLMF 8.17.1 with b = 1: I_x(a, 1) = x^a; with a = 1: I_x(1, b) = 1 - (1 - x)^b; symmetry
  // DLMF 8.17.4: I_x(a, b) = 1 - I_{1-x}(b, a); and I_{1/2}(a, a) = 1/2.
  for (double x : {0.01, 0.2, 0.5, 0.77, 0.999}) {
    EXPECT_NEAR(regularized_incomplete_beta(3.5, 1.0, x, 1.0 - x), std::pow(x, 3.5), 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(1.0, 7.25, x, 1.0 - x), 1.0 - std::pow(1.0 - x, 7.25), 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(2.5, 40.0, x, 1.0 - x) + regularized_incomplete_beta(40.0, 2.5, 1.0 - x, x),
                1.0, 1e-14);
  }
  EXPECT_NEAR(regularized_incomplete_beta(60.0, 60.0, 0.5, 0.5), 0.5, 1e-14);
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(-1.0, 2.0, 0.5, 0.5)));
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1.0, 2.0, 1.5, -0.5)));
}

TEST(BinpickDistributions, StudentTTwoSidedMatchesClosedForms) {
  for (double t : {0.0, 0.3, 1.0, 2.5, 12.0, 300.0}) {
    // df = 1 is the Cauchy distribution: P(|T| >= t) = 1 - (2/pi) atan(t).
    const double cauchy = 1.0 - 2.0 / std::numbers::pi * std::atan(t);
    EXPECT_NEAR(student_t_two_sided_p(t, 1.0), cauchy, 1e-14 + 1e-12 * cauchy) << t;
    EXPECT_NEAR(student_t_two_sided_p(-t, 1.0), cauchy, 1e-14 + 1e-12 * cauchy) << t;
    // df = 2: P(|T| >= t) = 1 - t / sqrt(t^2 + 2).
    const double two = 1.0 - t / std::sqrt(t * t + 2.0);
    EXPECT_NEAR(student_t_two_sided_p(t, 2.0), two, 1e-14 + 1e-9 * two) << t;
  }
  // Printed t tables: the 97.5 % point for 10 degrees of freedom is 2.228139, so p = 0.05.
  EXPECT_NEAR(student_t_two_sided_p(2.228139, 10.0), 0.05, 1e-6);
  // Large df tends to the normal: 1.959964 is the normal 97.5 % point.
  EXPECT_NEAR(student_t_two_sided_p(1.959964, 1e7), 0.05, 1e-6);
  // A far tail keeps its relative precision (df = 1: p ~ 2 / (pi t) for large t).
  EXPECT_NEAR(student_t_two_sided_p(1e8, 1.0) * std::numbers::pi * 1e8 / 2.0, 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(student_t_two_sided_p(1.0, 0.0)));
}

TEST(BinpickDistributions, FUpperTailMatchesClosedForms) {
  for (double f : {0.0, 0.5, 1.0, 4.0, 50.0}) {
    for (double d2 : {1.0, 3.0, 17.0, 200.0}) {
      // d1 = 2: P(F >= f) = (1 + 2 f / d2)^(-d2 / 2).
      const double expected = std::pow(1.0 + 2.0 * f / d2, -d2 / 2.0);
      EXPECT_NEAR(f_upper_tail(f, 2.0, d2), expected, 1e-14 + 1e-11 * expected) << f << " " << d2;
      // d1 = 1: F = T^2 with d2 degrees of freedom.
      EXPECT_NEAR(f_upper_tail(f, 1.0, d2), student_t_two_sided_p(std::sqrt(f), d2), 1e-13) << f << " " << d2;
    }
  }
  EXPECT_EQ(f_upper_tail(-1.0, 3.0, 4.0), 1.0);
}

// --- OLS on four points: (x, y) = (0, 1), (1, 3), (2, 2), (3, 5) ---
// x mean 1.5, y mean 2.75, Sxx = 5, Sxy = 5.5: slope 1.1, intercept 1.1.
// Residuals -0.1, 0.8, -1.3, 0.6: SSR = 2.7; TSS = 8.75; s^2 = 2.7 / 2 = 1.35.
// se(slope) = sqrt(s^2 / Sxx) = sqrt(0.27); se(intercept) = sqrt(s^2 (1/4 + 1.5^2 / 5)) = sqrt(0.945).
TEST(BinpickOls, FourPointsByHand) {
  Eigen::VectorXd y(4);
  y << 1, 3, 2, 5;
  Eigen::MatrixXd X(4, 1);
  X << 0, 1, 2, 3;
  auto fit = fit_ols(y, X);
  ASSERT_TRUE(fit) << fit.error().message();
  EXPECT_EQ(fit->n, 4U);
  EXPECT_EQ(fit->k, 2U);
  EXPECT_NEAR(fit->params(0), 1.1, 1e-14);
  EXPECT_NEAR(fit->params(1), 1.1, 1e-14);
  EXPECT_NEAR(fit->ssr, 2.7, 1e-13);
  EXPECT_NEAR(fit->centered_tss, 8.75, 1e-13);
  EXPECT_NEAR(fit->bse(1), std::sqrt(0.27), 1e-14);
  EXPECT_NEAR(fit->bse(0), std::sqrt(0.945), 1e-14);
  const double t_slope = 1.1 / std::sqrt(0.27);
  EXPECT_NEAR(fit->tvalues(1), t_slope, 1e-13);
  EXPECT_NEAR(fit->pvalues(1), 1.0 - t_slope / std::sqrt(t_slope * t_slope + 2.0), 1e-13);  // df 2 closed form
  EXPECT_DOUBLE_EQ(fit->df_resid, 2.0);
  EXPECT_DOUBLE_EQ(fit->df_model, 1.0);
  EXPECT_NEAR(fit->rsquared, 1.0 - 2.7 / 8.75, 1e-14);
  EXPECT_NEAR(fit->rsquared_adj, 1.0 - 3.0 / 2.0 * (2.7 / 8.75), 1e-14);
  EXPECT_NEAR(fit->fvalue, 6.05 / 1.35, 1e-12);  // ESS / 1 over s^2; equals t^2
  EXPECT_NEAR(fit->f_pvalue, fit->pvalues(1), 1e-13);
  const double llf = -2.0 * (std::log(2.0 * std::numbers::pi) + std::log(2.7 / 4.0) + 1.0);
  EXPECT_NEAR(fit->llf, llf, 1e-13);
  EXPECT_NEAR(fit->aic, -2.0 * llf + 4.0, 1e-12);
}

TEST(BinpickOls, LineThroughKnownPointsIsRecovered) {
  // y = 2 + 3 a - 0.5 b exactly: the fit returns the law and a residual of rounding size.
  Eigen::MatrixXd X(6, 2);
  X << 0, 1, 1, 4, 2, 2, 3, 8, 4, 0, 5, 5;
  const Eigen::VectorXd y = (2.0 + 3.0 * X.col(0).array() - 0.5 * X.col(1).array()).matrix();
  auto fit = fit_ols(y, X);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->params(0), 2.0, 1e-12);
  EXPECT_NEAR(fit->params(1), 3.0, 1e-12);
  EXPECT_NEAR(fit->params(2), -0.5, 1e-12);
  EXPECT_LT(fit->ssr, 1e-20);
  EXPECT_NEAR(fit->rsquared, 1.0, 1e-12);
}

TEST(BinpickOls, InterceptOnlyModelIsTheMean) {
  Eigen::VectorXd y(5);
  y << 1, 2, 3, 4, 10;  // mean 4, SSR = 9 + 4 + 1 + 0 + 36 = 50, s^2 = 50 / 4
  auto fit = fit_ols(y, Eigen::MatrixXd(5, 0));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->params(0), 4.0, 1e-14);
  EXPECT_NEAR(fit->bse(0), std::sqrt(12.5 / 5.0), 1e-14);
  EXPECT_DOUBLE_EQ(fit->rsquared, 0.0);
  EXPECT_TRUE(std::isnan(fit->fvalue));  // statsmodels: no model degrees of freedom, no F
  EXPECT_NEAR(fit->aic, 5.0 * (std::log(2.0 * std::numbers::pi) + std::log(10.0) + 1.0) + 2.0, 1e-12);
}

TEST(BinpickOls, UnitsDoNotChangeTheFit) {
  // Rescaling a regressor by 1e6 scales its coefficient by 1e-6 and leaves AIC and R^2 alone.
  Eigen::MatrixXd X(8, 2);
  X << 1, 0.3, 2, 0.1, 3, 0.7, 4, 0.2, 5, 0.9, 6, 0.4, 7, 0.5, 8, 0.8;
  Eigen::VectorXd y(8);
  y << 3.1, 4.8, 7.7, 8.6, 12.1, 12.9, 15.2, 17.8;
  auto a = fit_ols(y, X);
  X.col(1) *= 1e6;
  auto b = fit_ols(y, X);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(b->params(2) * 1e6, a->params(2), 1e-9 * std::fabs(a->params(2)));
  EXPECT_NEAR(b->aic, a->aic, 1e-9 * std::fabs(a->aic));
  EXPECT_NEAR(b->rsquared, a->rsquared, 1e-12);
}

TEST(BinpickOls, CollinearColumnIsAClearError) {
  Eigen::MatrixXd X(6, 3);
  X.col(0) << 1, 2, 3, 4, 5, 7;
  X.col(1) << 0, 1, 0, 2, 1, 1;
  X.col(2) = 2.0 * X.col(0) - X.col(1);  // perfectly collinear
  Eigen::VectorXd y(6);
  y << 1, 2, 2, 4, 5, 6;
  const std::vector<std::string> names = {"mX", "mY", "dV1"};
  auto fit = fit_ols(y, X, &names);
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().code, core::Errc::invalid_argument);
  EXPECT_NE(fit.error().message().find("rank-deficient"), std::string_view::npos) << fit.error().message();
  // A constant column duplicates the intercept.
  Eigen::MatrixXd C(6, 1);
  C.setConstant(3.0);
  auto constant = fit_ols(y, C);
  ASSERT_FALSE(constant);
  EXPECT_NE(constant.error().message().find("rank-deficient"), std::string_view::npos) << constant.error().message();
}

TEST(BinpickOls, TooFewRowsAndBadValuesAreErrors) {
  Eigen::MatrixXd X(3, 2);
  X << 1, 2, 3, 1, 0, 5;
  Eigen::VectorXd y(3);
  y << 1, 2, 4;
  auto few = fit_ols(y, X);  // n = 3 = k: no residual degree of freedom
  ASSERT_FALSE(few);
  EXPECT_NE(few.error().message().find("more rows than parameters"), std::string_view::npos);
  Eigen::MatrixXd X1(3, 1);
  X1 << 1, 2, 3;
  y(1) = std::nan("");
  EXPECT_FALSE(fit_ols(y, X1));
  y << 2, 2, 2;
  auto flat = fit_ols(y, X1);
  ASSERT_FALSE(flat);
  EXPECT_NE(flat.error().message().find("constant"), std::string_view::npos);
  EXPECT_FALSE(fit_ols(Eigen::VectorXd::Ones(4), X1));  // row counts differ
}

}  // namespace
}  // namespace edgepose::est::binpick
