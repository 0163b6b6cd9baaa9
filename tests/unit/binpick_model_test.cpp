// SPDX-License-Identifier: Apache-2.0
// The linear pose model: hand-evaluated predictions, the JSON model file round trip, and the
// refusals (another version, a missing axis, an unknown variable, a non-finite feature); and
// the feature-table CSV reader's one-line errors naming file, line and column.
#include <gtest/gtest.h>

#include <cmath>

#include "edgepose/est/bin_picking/feature_table.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"

namespace edgepose::est::binpick {
namespace {

LinearPoseModel two_term_model() {
  LinearPoseModel m;
  for (std::size_t a = 0; a < kAxisCount; ++a) m.axes[a].intercept = static_cast<double>(a);
  // X = 1.5 + 0.25 mX - 2 dV1
  m.axes[0].intercept = 1.5;
  m.axes[0].term_count = 2;
  m.axes[0].terms = {1, 4};
  m.axes[0].coef = {0.25, -2.0};
  // U = -3 + 1.0 mU
  m.axes[3].intercept = -3.0;
  m.axes[3].term_count = 1;
  m.axes[3].terms = {3};
  m.axes[3].coef = {1.0};
  return m;
}

FeatureVector features() {
  FeatureVector f{};
  f[1] = 100.0;  // mX
  f[3] = 30.0;   // mU
  f[4] = 1.25;   // dV1
  return f;
}

TEST(BinpickModel, PredictEvaluatesTheEquations) {
  LinearPoseModel m = two_term_model();
  auto p = m.predict(features());
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ((*p)[0], 1.5 + 25.0 - 2.5);  // by hand: 24
  EXPECT_DOUBLE_EQ((*p)[1], 1.0);                // intercept only
  EXPECT_DOUBLE_EQ((*p)[3], 27.0);
  EXPECT_EQ(m.stats().predictions, 1U);
}

TEST(BinpickModel, NonFiniteUsedFeatureIsRefusedUnusedIsIgnored) {
  LinearPoseModel m = two_term_model();
  FeatureVector f = features();
  f[0] = std::nan("");  // mS: no equation uses it
  EXPECT_TRUE(m.predict(f));
  f[4] = INFINITY;  // dV1: X uses it
  auto p = m.predict(f);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, core::Errc::invalid_argument);
  EXPECT_NE(p.error().message().find("dV1"), std::string_view::npos);
  EXPECT_EQ(m.stats().rejected_inputs, 1U);
}

TEST(BinpickModel, JsonRoundTripKeepsEveryBit) {
  LinearPoseModel m = two_term_model();
  m.axes[0].coef[0] = 0.1 + 0.2;  // not a short decimal: must round-trip exactly
  m.axes[0].se[0] = 1e-3;
  m.axes[0].rsquared = 0.987654321;
  m.selection = "forward";
  auto back = LinearPoseModel::from_json(m.to_json(), "model.json");
  ASSERT_TRUE(back) << back.error().message();
  EXPECT_EQ(back->selection, "forward");
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    EXPECT_EQ(back->axes[a].intercept, m.axes[a].intercept);
    ASSERT_EQ(back->axes[a].term_count, m.axes[a].term_count);
    for (std::size_t i = 0; i < m.axes[a].term_count; ++i) {
      EXPECT_EQ(back->axes[a].terms[i], m.axes[a].terms[i]);
      EXPECT_EQ(back->axes[a].coef[i], m.axes[a].coef[i]);
    }
  }
  EXPECT_EQ(back->axes[0].rsquared, 0.987654321);
  EXPECT_EQ(back->predict(features())->at(0), m.predict(features())->at(0));
}

TEST(BinpickModel, FileRefusals) {
  const std::string good = two_term_model().to_json();
  auto expect_error = [](const std::string& text, core::Errc code, const std::string& needle) {
    auto r = LinearPoseModel::from_json(text, "model.json");
    ASSERT_FALSE(r) << needle;
    EXPECT_EQ(r.error().code, code) << r.error().message();
    EXPECT_NE(r.error().message().find(needle), std::string_view::npos) << r.error().message();
    EXPECT_NE(r.error().message().find("model.json"), std::string_view::npos);
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expect_error(replaced("\"version\": 1", "\"version\": 2"), core::Errc::unsupported, "version 2");
  expect_error(replaced("\"version\": 1", "\"versio\": 1"), core::Errc::unsupported, "version missing");
  expect_error(replaced("\"W\": {", "\"W_\": {"), core::Errc::invalid_config, "axis W missing");
  expect_error(replaced("\"mX\"", "\"mZ\""), core::Errc::corrupt_data, "unknown variable 'mZ'");
  expect_error(replaced("\"format\": \"edgepose", "\"format\": \"other"), core::Errc::unsupported, "format");
  expect_error(good.substr(0, good.size() / 2), core::Errc::corrupt_data, "not a JSON object");
  expect_error(replaced("\"coef\": 0.25", "\"coef\": \"0.25\""), core::Errc::corrupt_data, "coef must be a finite number");
  EXPECT_EQ(LinearPoseModel::load("/nonexistent/model.json").error().code, core::Errc::not_found);
}

TEST(BinpickFeatureTable, ParsesNumbersAndNames) {
  auto t = parse_feature_table("id, mX ,X\r\n0,1.5,-2e3\n\n1, +4 ,0.125\n", "f.csv");
  ASSERT_TRUE(t) << t.error().message();
  EXPECT_EQ(t->columns, (std::vector<std::string>{"id", "mX", "X"}));
  ASSERT_EQ(t->values.rows(), 2);
  EXPECT_EQ(t->values(0, 2), -2000.0);
  EXPECT_EQ(t->values(1, 1), 4.0);
  EXPECT_EQ(t->values(1, 2), 0.125);
  EXPECT_EQ(t->column("X"), 2U);
  EXPECT_FALSE(t->column("Y"));
}

TEST(BinpickFeatureTable, ErrorsNameFileLineAndColumn) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    auto t = parse_feature_table(text, "feat.csv");
    ASSERT_FALSE(t) << needle;
    EXPECT_NE(t.error().message().find(needle), std::string_view::npos) << t.error().message();
    EXPECT_NE(t.error().message().find("feat.csv"), std::string_view::npos);
  };
  expect_error("mX,mY,X\n1,2,3\n4,5\n", "line 3: 2 fields, the header has 3 (column 3 'X' is missing)");
  expect_error("mX,mY,X\n1,2,3,4\n", "line 2: 4 fields, the header has 3 (column 4 has no name)");
  expect_error("mX,mY,X\n1,2,3\n4,abc,6\n", "line 3, column 2 (mY): 'abc' is not a finite number");
  expect_error("mX,mY,X\n1,nan,3\n", "column 2 (mY): 'nan' is not a finite number");
  expect_error("mX,mY,X\n1,,3\n", "column 2 (mY): '' is not");
  expect_error("mX,,X\n", "line 1, column 2: empty column name");
  expect_error("mX,mX\n1,2\n", "'mX' repeated");
  expect_error("", "empty");
  expect_error("mX,Y\n", "no data rows");
}

}  // namespace
}  // namespace edgepose::est::binpick
