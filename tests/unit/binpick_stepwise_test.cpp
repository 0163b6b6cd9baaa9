// SPDX-License-Identifier: Apache-2.0
// Stepwise AIC selection on a synthetic table with a known law and decoys: the true variables
// are found, the estimates agree with the law, and the stop rule holds (no single move left
// lowers AIC), checked here by refitting every neighbour independently of the search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "binpick_synthetic_table.hpp"
#include "edgepose/est/bin_picking/stepwise_aic.hpp"

namespace edgepose::est::binpick {
namespace {

const std::vector<std::string> kCandidates = {"mS", "mX", "mY", "mU", "dV1", "dV2", "dW1", "dW2", "dT1", "dT2", "dD1"};

struct Data {
  Eigen::MatrixXd X;
  test::SyntheticTable table = test::make_synthetic_table();
  Eigen::VectorXd target(const std::string& name) const {
    const std::vector<double> v = table.column(name);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  Data() {
    X.resize(static_cast<Eigen::Index>(table.rows.size()), static_cast<Eigen::Index>(kCandidates.size()));
    for (std::size_t c = 0; c < kCandidates.size(); ++c) X.col(static_cast<Eigen::Index>(c)) = target(kCandidates[c]);
  }
};

std::vector<std::string> names_of(const std::vector<std::size_t>& cols) {
  std::vector<std::string> out;
  for (std::size_t c : cols) out.push_back(kCandidates[c]);
  return out;
}

double aic_of(const Data& d, const Eigen::VectorXd& y, const std::vector<std::size_t>& cols) {
  Eigen::MatrixXd X(d.X.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) X.col(static_cast<Eigen::Index>(i)) = d.X.col(static_cast<Eigen::Index>(cols[i]));
  auto fit = fit_ols(y, X);
  return fit ? fit->aic : INFINITY;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(BinpickStepwise, FindsTheLawInEveryDirection) {
  const Data d;
  struct Case { std::string target; std::vector<std::string> law; };
  const std::vector<Case> cases = {{"X", {"mX", "mY"}}, {"U", {"mU"}}, {"Z", {"mS", "dV1"}}, {"W", {"dT1", "dT2"}}};
  for (const Case& c : cases) {
    for (auto dir : {SelectionDirection::forward, SelectionDirection::backward, SelectionDirection::both}) {
      auto r = select_stepwise_aic(d.target(c.target), d.X, dir, &kCandidates);
      ASSERT_TRUE(r) << r.error().message();
      const std::vector<std::string> chosen = names_of(r->selected);
      for (const std::string& v : c.law) EXPECT_TRUE(contains(chosen, v)) << c.target << " " << to_string(dir) << " lacks " << v;
      EXPECT_LT(r->fit.aic, r->start_aic + 1e-12);
      EXPECT_EQ(r->fit.k, r->selected.size() + 1);
    }
  }
}

TEST(BinpickStepwise, EstimatesAgreeWithTheLaw) {
  const Data d;
  auto r = select_stepwise_aic(d.target("X"), d.X, SelectionDirection::both, &kCandidates);
  ASSERT_TRUE(r);
  const std::vector<std::string> chosen = names_of(r->selected);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i + 1);
    double truth = 0.0;  // decoys: the law's coefficient is zero
    if (chosen[i] == "mX") truth = test::kLawX[1];
    if (chosen[i] == "mY") truth = test::kLawX[2];
    EXPECT_LT(std::fabs(r->fit.params(e) - truth), 4.5 * r->fit.bse(e)) << chosen[i];
  }
  // The noise was N(0, 0.3): the residual scale estimates it.
  EXPECT_NEAR(std::sqrt(r->fit.scale), 0.3, 0.06);
}

TEST(BinpickStepwise, StopsOnlyWhenNoMoveLowersAic) {
  const Data d;
  for (const std::string target : {"X", "Y", "Z", "U", "V", "W"}) {
    const Eigen::VectorXd y = d.target(target);
    for (auto dir : {SelectionDirection::forward, SelectionDirection::backward, SelectionDirection::both}) {
      auto r = select_stepwise_aic(y, d.X, dir, &kCandidates);
      ASSERT_TRUE(r);
      const double final_aic = aic_of(d, y, r->selected);
      EXPECT_NEAR(r->fit.aic, final_aic, 1e-9 * std::fabs(final_aic));
      if (dir != SelectionDirection::backward) {
        for (std::size_t j = 0; j < kCandidates.size(); ++j) {
          if (std::find(r->selected.begin(), r->selected.end(), j) != r->selected.end()) continue;
          auto trial = r->selected;
          trial.push_back(j);
          EXPECT_GE(aic_of(d, y, trial), final_aic) << target << " adding " << kCandidates[j];
        }
      }
      if (dir != SelectionDirection::forward) {
        for (std::size_t i = 0; i < r->selected.size(); ++i) {
          auto trial = r->selected;
          trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(i));
          EXPECT_GE(aic_of(d, y, trial), final_aic) << target << " dropping " << kCandidates[r->selected[i]];
        }
      }
      // Each accepted move lowered AIC, and the path replays to the selection.
      double previous = r->start_aic;
      std::vector<std::size_t> replay;
      if (dir == SelectionDirection::backward) {
        for (std::size_t j = 0; j < kCandidates.size(); ++j) replay.push_back(j);
      }
      for (const SelectionStep& s : r->steps) {
        EXPECT_LT(s.aic, previous);
        previous = s.aic;
        if (s.added) {
          replay.push_back(s.column);
        } else {
          replay.erase(std::find(replay.begin(), replay.end(), s.column));
        }
      }
      EXPECT_EQ(replay, r->selected);
    }
  }
}

TEST(BinpickStepwise, ForwardTakesTheStrongestVariableFirst) {
  // U = 0.5 + 0.99 mU + N(0, 0.2) with mU spread over 180 deg: mU explains nearly everything.
  const Data d;
  auto r = select_stepwise_aic(d.target("U"), d.X, SelectionDirection::forward, &kCandidates);
  ASSERT_TRUE(r);
  ASSERT_FALSE(r->steps.empty());
  EXPECT_EQ(kCandidates[r->steps.front().column], "mU");
  EXPECT_TRUE(r->steps.front().added);
}

TEST(BinpickStepwise, CollinearCandidateIsSkippedForwardAndRefusedBackward) {
  const Data d;
  Eigen::MatrixXd X(d.X.rows(), 3);
  X.col(0) = d.X.col(1);  // mX
  X.col(1) = d.X.col(2);  // mY
  X.col(2) = X.col(0) + 2.0 * X.col(1);
  const std::vector<std::string> names = {"mX", "mY", "dup"};
  auto fwd = select_stepwise_aic(d.target("X"), X, SelectionDirection::forward, &names);
  ASSERT_TRUE(fwd);
  EXPECT_EQ(fwd->selected.size(), 2U);  // the third is a combination of the first two
  EXPECT_GT(fwd->skipped_fits, 0U);
  auto bwd = select_stepwise_aic(d.target("X"), X, SelectionDirection::backward, &names);
  ASSERT_FALSE(bwd);
  EXPECT_NE(bwd.error().message().find("rank-deficient"), std::string_view::npos);
}

TEST(BinpickStepwise, DirectionNamesRoundTrip) {
  for (auto dir : {SelectionDirection::forward, SelectionDirection::backward, SelectionDirection::both}) {
    EXPECT_EQ(parse_selection_direction(to_string(dir)), dir);
  }
  EXPECT_FALSE(parse_selection_direction("sideways"));
}

}  // namespace
}  // namespace edgepose::est::binpick
