// SPDX-License-Identifier: Apache-2.0
// `edgepose binpick fit` end to end: statsmodels (Debian python3-statsmodels, driven by
// binpick_statsmodels_oracle.py) fits the same tables and must agree with the CLI's --json
// output to 1e-9 relative in coefficients, standard errors, t, R^2, adjusted R^2, F, llf and
// AIC, and exactly in the selected variables and the search path, in every direction; plus the
// CLI's one-line errors for bad tables and the model file it writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>

#include "binpick_synthetic_table.hpp"
#include "cli_process.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"
#include "test_files.hpp"

namespace edgepose::test {
namespace {

using nlohmann::json;

const std::string kOracle = std::string(EDGEPOSE_SOURCE_DIR) + "/tests/integration/binpick_statsmodels_oracle.py";

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (!line.empty()) out.push_back(json::parse(line));
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

struct Oracle {
  int exit_code = -1;
  std::string out;
};

// Runs the python oracle (through coreutils timeout, so a hang fails instead of blocking).
Oracle run_oracle(const std::string& table, const std::string& targets, const std::string& select) {
  const std::string cmd = "timeout 120 /usr/bin/python3 " + kOracle + " --table " + table + " --targets " + targets +
                          " --select " + select + " 2>&1";
  Oracle o;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) o.out += buf;
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

bool statsmodels_present() {
  return std::system("/usr/bin/python3 -c 'import statsmodels' >/dev/null 2>&1") == 0;
}

// Largest relative differences seen, printed at the end (docs/bin-picking-regression.md quotes them).
struct Worst {
  double coef = 0, se = 0, t = 0, p = 0, r2 = 0, f = 0, llf = 0, aic = 0;
};

double rel(double a, double b) {
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return scale == 0 ? 0.0 : std::fabs(a - b) / scale;
}

void expect_close(const json& ours, const json& theirs, const char* key, double tol, double& worst, const std::string& what) {
  if (theirs.is_null() || ours.is_null()) {
    EXPECT_EQ(ours.is_null(), theirs.is_null()) << what << " " << key;
    return;
  }
  const double r = rel(ours.get<double>(), theirs.get<double>());
  worst = std::max(worst, r);
  EXPECT_LE(r, tol) << what << " " << key << ": ours " << ours << " statsmodels " << theirs;
}

void compare_with_statsmodels(const std::string& csv_path, const std::string& targets, Worst& worst,
                              std::size_t* drops_seen = nullptr) {
  for (const std::string select : {"forward", "backward", "both"}) {
    const CliResult cli = run_cli({"binpick", "fit", "--table", csv_path, "--targets", targets, "--select", select, "--json"});
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    const Oracle oracle = run_oracle(csv_path, targets, select);
    ASSERT_EQ(oracle.exit_code, 0) << oracle.out;
    const std::vector<json> ours = json_lines(cli.out);
    const std::vector<json> theirs = json_lines(oracle.out);
    ASSERT_EQ(ours.size(), theirs.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      const json& a = ours[i];
      const json& b = theirs[i];
      const std::string what = a["target"].get<std::string>() + " " + select;
      ASSERT_EQ(a["target"], b["target"]);
      EXPECT_EQ(a["n"], b["n"]) << what;
      EXPECT_EQ(a["selected"], b["selected"]) << what;
      ASSERT_EQ(a["steps"].size(), b["steps"].size()) << what;
      for (std::size_t s = 0; s < a["steps"].size(); ++s) {
        EXPECT_EQ(a["steps"][s]["action"], b["steps"][s]["action"]) << what;
        EXPECT_EQ(a["steps"][s]["variable"], b["steps"][s]["variable"]) << what;
        expect_close(a["steps"][s]["aic"], b["steps"][s]["aic"], "step aic", 1e-9, worst.aic, what);
        if (drops_seen && a["steps"][s]["action"] == "drop" && select == "both") ++*drops_seen;
      }
      expect_close(a["start_aic"], b["start_aic"], "start_aic", 1e-9, worst.aic, what);
      ASSERT_EQ(a["coefficients"].size(), b["coefficients"].size()) << what;
      for (std::size_t c = 0; c < a["coefficients"].size(); ++c) {
        const json& ca = a["coefficients"][c];
        const json& cb = b["coefficients"][c];
        EXPECT_EQ(ca["name"], cb["name"]) << what;
        const std::string term = what + " " + ca["name"].get<std::string>();
        expect_close(ca["coef"], cb["coef"], "coef", 1e-9, worst.coef, term);
        expect_close(ca["se"], cb["se"], "se", 1e-9, worst.se, term);
        expect_close(ca["t"], cb["t"], "t", 1e-9, worst.t, term);
        // p: scipy's t.sf and our incomplete beta; deep tails (< 1e-280) may underflow differently.
        if (std::max(ca["p"].get<double>(), cb["p"].get<double>()) > 1e-280) {
          expect_close(ca["p"], cb["p"], "p", 1e-7, worst.p, term);
        }
      }
      expect_close(a["r2"], b["r2"], "r2", 1e-9, worst.r2, what);
      expect_close(a["adj_r2"], b["adj_r2"], "adj_r2", 1e-9, worst.r2, what);
      expect_close(a["f"], b["f"], "f", 1e-9, worst.f, what);
      expect_close(a["llf"], b["llf"], "llf", 1e-9, worst.llf, what);
      expect_close(a["aic"], b["aic"], "aic", 1e-9, worst.aic, what);
      EXPECT_EQ(a["df_model"], b["df_model"]) << what;
      EXPECT_EQ(a["df_resid"], b["df_resid"]) << what;
    }
  }
}

void print_worst(const char* table, const Worst& w) {
  std::printf("statsmodels vs edgepose, %s: max relative difference coef %.2g, se %.2g, t %.2g, p %.2g, "
              "R^2 %.2g, F %.2g, llf %.2g, AIC %.2g\n",
              table, w.coef, w.se, w.t, w.p, w.r2, w.f, w.llf, w.aic);
}

TEST(BinpickFitOracle, AgreesWithStatsmodelsOnTheSyntheticTable) {
  if (!statsmodels_present()) GTEST_SKIP() << "SKIPPED LOUDLY: python3-statsmodels is not installed (apt-get install python3-statsmodels)";
  const std::string dir = scratch_dir("binpick_oracle");
  write_bytes(dir + "/features.csv", make_synthetic_table().csv());
  Worst worst;
  compare_with_statsmodels(dir + "/features.csv", "X,Y,Z,U,V,W", worst);
  print_worst("120-row table, 6 targets x 3 directions", worst);
}

TEST(BinpickFitOracle, AgreesOnABothWaySearchThatDrops) {
  // dD1 is a noisy copy of mX + mY, and X = mX + mY + small noise: dD1 enters first, then mX
  // and mY make it redundant and the both-way search drops it (checked: a drop must occur).
  if (!statsmodels_present()) GTEST_SKIP() << "SKIPPED LOUDLY: python3-statsmodels is not installed";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  SyntheticTable t;
  t.columns = {"mX", "mY", "dD1", "X"};
  for (int i = 0; i < 40; ++i) {
    const double a = g(rng), b = g(rng);
    const double dD1 = a + b + 0.3 * g(rng);
    t.rows.push_back({a, b, dD1, a + b + 0.1 * g(rng)});
  }
  const std::string dir = scratch_dir("binpick_oracle_drop");
  write_bytes(dir + "/features.csv", t.csv());
  Worst worst;
  std::size_t drops = 0;
  compare_with_statsmodels(dir + "/features.csv", "X", worst, &drops);
  EXPECT_GT(drops, 0U);
  print_worst("40-row table with a redundant proxy", worst);
}

// --- the CLI's own behaviour ---

void expect_one_line_error(const CliResult& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " not in: " << r.err;
}

TEST(BinpickFitCli, BadTablesGiveOneLineNamingFileLineAndColumn) {
  const std::string dir = scratch_dir("binpick_bad");
  write_bytes(dir + "/ragged.csv", "mX,mY,X\n1,2,3\n4,5\n");
  write_bytes(dir + "/word.csv", "mX,mY,X\n1,2,3\n4,five,6\n");
  write_bytes(dir + "/good.csv", make_synthetic_table(30).csv());
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/ragged.csv", "--targets", "X", "--json"}),
                        {"ragged.csv", "line 3", "column 3 'X'"});
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/word.csv", "--targets", "X"}),
                        {"word.csv", "line 3", "column 2 (mY)", "'five'"});
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/good.csv", "--targets", "X,Q"}),
                        {"good.csv", "no target column 'Q'"});
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/missing.csv"}), {"cannot open", "missing.csv"});
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/good.csv", "--select", "sideways"}), {"--select"});
  expect_one_line_error(run_cli({"binpick", "fit"}), {"--table"});
  expect_one_line_error(run_cli({"binpick", "fit", "--table", dir + "/good.csv", "--targets", "X", "--out", dir + "/m.json"}),
                        {"all six targets", "missing Y"});
  expect_one_line_error(run_cli({"binpick", "nosuch"}), {"unknown tool"});
}

TEST(BinpickFitCli, ModelFileReproducesThePrintedEquations) {
  const std::string dir = scratch_dir("binpick_model");
  const SyntheticTable table = make_synthetic_table();
  write_bytes(dir + "/features.csv", table.csv());
  const CliResult r = run_cli({"binpick", "fit", "--table", dir + "/features.csv", "--select", "forward", "--out",
                               dir + "/model.json", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<json> lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 6U);
  auto model = est::binpick::LinearPoseModel::load(dir + "/model.json");
  ASSERT_TRUE(model) << model.error().message();
  EXPECT_EQ(model->selection, "forward");
  // Predict the first rows from the file, and by hand from the printed coefficients.
  for (std::size_t row = 0; row < 5; ++row) {
    est::binpick::FeatureVector f{};
    f.fill(std::nan(""));  // dD2 is absent from the table: no equation may read it
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (auto i = est::binpick::feature_index(table.columns[c])) f[*i] = table.rows[row][c];
    }
    auto pose = model->predict(f);
    ASSERT_TRUE(pose) << pose.error().message();
    for (std::size_t a = 0; a < 6; ++a) {
      double by_hand = 0;
      for (const json& c : lines[a]["coefficients"]) {
        const std::string name = c["name"];
        by_hand += c["coef"].get<double>() * (name == "const" ? 1.0 : f[*est::binpick::feature_index(name)]);
      }
      EXPECT_NEAR((*pose)[a], by_hand, 1e-9 * std::max(1.0, std::fabs(by_hand))) << lines[a]["target"];
    }
  }
}

TEST(BinpickFitCli, ReadableTableNamesEachTarget) {
  const std::string dir = scratch_dir("binpick_text");
  write_bytes(dir + "/features.csv", make_synthetic_table(60).csv());
  const CliResult r = run_cli({"binpick", "fit", "--table", dir + "/features.csv", "--targets", "X,U"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("target X (both selection, n = 60): mX, mY"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("target U"), std::string::npos);
  EXPECT_NE(r.out.find("adj R^2"), std::string::npos);
}

}  // namespace
}  // namespace edgepose::test
