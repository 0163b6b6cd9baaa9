// SPDX-License-Identifier: Apache-2.0
// edgepose binpick: bin-picking tools. `fit`: OLS per pose axis with stepwise AIC selection
// from a table of the paper's image variables (docs/bin-picking-regression.md).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/est/bin_picking/feature_table.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"
#include "edgepose/est/bin_picking/stepwise_aic.hpp"

namespace edgepose::tools {
namespace {

namespace bp = est::binpick;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kFitUsage =
    "usage: edgepose binpick fit --table features.csv [--targets X,Y,Z,U,V,W] [--select forward|backward|both]\n"
    "                            [--out model.json] [--json]\n\n"
    "Fits one OLS model per target column on the paper's variables present in the table\n"
    "(mS mX mY mU dV1 dV2 dW1 dW2 dT1 dT2 dD1 dD2), chosen by stepwise AIC (default both), and prints\n"
    "the selected variables in order, coefficients with standard errors, t and p-values, R^2, adjusted\n"
    "R^2, F, log-likelihood and AIC (statsmodels' definitions). --json: one JSON line per target.\n"
    "--out writes the model file the board loads (needs all six targets X Y Z U V W).";

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

struct TargetFit {
  std::string target;
  std::vector<std::string> variable_names;  ///< the candidate columns, in table order
  bp::SelectionResult result;
};

ordered_json to_json(const TargetFit& t, bp::SelectionDirection direction) {
  const bp::OlsFit& f = t.result.fit;
  ordered_json j;
  j["target"] = t.target;
  j["select"] = bp::to_string(direction);
  j["n"] = f.n;
  j["candidates"] = t.variable_names;
  ordered_json selected = ordered_json::array();
  for (std::size_t c : t.result.selected) selected.push_back(t.variable_names[c]);
  j["selected"] = selected;
  ordered_json steps = ordered_json::array();
  for (const bp::SelectionStep& s : t.result.steps) {
    steps.push_back({{"action", s.added ? "add" : "drop"}, {"variable", t.variable_names[s.column]}, {"aic", s.aic}});
  }
  j["start_aic"] = t.result.start_aic;
  j["steps"] = steps;
  ordered_json coefs = ordered_json::array();
  for (std::size_t i = 0; i < f.k; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    coefs.push_back({{"name", i == 0 ? std::string("const") : t.variable_names[t.result.selected[i - 1]]},
                     {"coef", f.params(e)}, {"se", number(f.bse(e))}, {"t", number(f.tvalues(e))},
                     {"p", number(f.pvalues(e))}});
  }
  j["coefficients"] = coefs;
  j["r2"] = f.rsquared;
  j["adj_r2"] = f.rsquared_adj;
  j["f"] = number(f.fvalue);
  j["f_p"] = number(f.f_pvalue);
  j["df_model"] = f.df_model;
  j["df_resid"] = f.df_resid;
  j["llf"] = f.llf;
  j["aic"] = f.aic;
  j["rmse"] = std::sqrt(f.ssr / static_cast<double>(f.n));
  return j;
}

void print_table(const TargetFit& t, bp::SelectionDirection direction) {
  const bp::OlsFit& f = t.result.fit;
  std::printf("target %s (%s selection, n = %zu): ", t.target.c_str(), std::string(bp::to_string(direction)).c_str(), f.n);
  if (t.result.selected.empty()) std::printf("no variable lowers AIC; intercept only");
  for (std::size_t i = 0; i < t.result.selected.size(); ++i) {
    std::printf("%s%s", i ? ", " : "", t.variable_names[t.result.selected[i]].c_str());
  }
  std::printf("\n  %-8s %16s %14s %10s %11s\n", "term", "coef", "std err", "t", "P>|t|");
  for (std::size_t i = 0; i < f.k; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const std::string name = i == 0 ? "const" : t.variable_names[t.result.selected[i - 1]];
    std::printf("  %-8s %16.8g %14.6g %10.4g %11.4g\n", name.c_str(), f.params(e), f.bse(e), f.tvalues(e), f.pvalues(e));
  }
  std::printf("  R^2 %.6f  adj R^2 %.6f  F %.6g (p %.4g)  llf %.6f  AIC %.6f  RMSE %.6g\n\n", f.rsquared,
              f.rsquared_adj, f.fvalue, f.f_pvalue, f.llf, f.aic, std::sqrt(f.ssr / static_cast<double>(f.n)));
}

// The fitted equation of one axis, for the model file.
bp::AxisEquation to_equation(const TargetFit& t) {
  const bp::OlsFit& f = t.result.fit;
  bp::AxisEquation eq;
  eq.intercept = f.params(0);
  eq.intercept_se = f.bse(0);
  for (std::size_t i = 0; i < t.result.selected.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i + 1);
    eq.terms[i] = static_cast<std::uint8_t>(*bp::feature_index(t.variable_names[t.result.selected[i]]));
    eq.coef[i] = f.params(e);
    eq.se[i] = f.bse(e);
  }
  eq.term_count = t.result.selected.size();
  eq.rsquared = f.rsquared;
  eq.rsquared_adj = f.rsquared_adj;
  eq.aic = f.aic;
  eq.n = f.n;
  return eq;
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "edgepose binpick fit: %s\n", message.c_str());
  return kExitUsage;
}

int cmd_binpick_fit(int argc, char** argv) {
  const CliArgs args(argc, argv, 3, {"--json", "--help"}, {"--table", "--targets", "--select", "--out"});
  if (args.flag("--help")) {
    std::puts(kFitUsage);
    return kExitOk;
  }
  if (!args.error().empty()) return usage_error(args.error());
  if (!args.positionals().empty()) return usage_error("unexpected argument '" + args.positionals().front() + "'");
  if (!args.option("--table")) return usage_error("--table FILE is required");
  const std::string path = *args.option("--table");
  const auto direction = bp::parse_selection_direction(args.option("--select").value_or("both"));
  if (!direction) return usage_error("--select must be forward, backward or both");
  const std::vector<std::string> targets = split_commas(args.option("--targets").value_or("X,Y,Z,U,V,W"));
  if (targets.empty()) return usage_error("--targets needs at least one column name");

  std::ifstream in(path, std::ios::binary);
  if (!in) return usage_error("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  auto table = bp::parse_feature_table(text.str(), path.c_str());
  if (!table) return usage_error(std::string(table.error().message()));

  // The paper's variables present in the table, in the table's column order.
  std::vector<std::string> variable_names;
  std::vector<Eigen::Index> variable_columns;
  for (std::size_t c = 0; c < table->columns.size(); ++c) {
    if (bp::feature_index(table->columns[c])) {
      variable_names.push_back(table->columns[c]);
      variable_columns.push_back(static_cast<Eigen::Index>(c));
    }
  }
  if (variable_names.empty()) {
    return usage_error(path + ": none of the variables mS mX mY mU dV1 dV2 dW1 dW2 dT1 dT2 dD1 dD2 is a column");
  }
  Eigen::MatrixXd candidates(table->values.rows(), static_cast<Eigen::Index>(variable_columns.size()));
  for (std::size_t i = 0; i < variable_columns.size(); ++i) {
    candidates.col(static_cast<Eigen::Index>(i)) = table->values.col(variable_columns[i]);
  }

  std::vector<TargetFit> fits;
  for (const std::string& target : targets) {
    const auto column = table->column(target);
    if (!column) return usage_error(path + ": no target column '" + target + "'");
    if (bp::feature_index(target)) return usage_error("target '" + target + "' is one of the variables");
    const Eigen::VectorXd y = table->values.col(static_cast<Eigen::Index>(*column));
    auto result = bp::select_stepwise_aic(y, candidates, *direction, &variable_names);
    if (!result) return usage_error(path + ": target " + target + ": " + std::string(result.error().message()));
    fits.push_back({target, variable_names, std::move(*result)});
  }

  if (const auto out = args.option("--out")) {
    bp::LinearPoseModel model;
    model.selection = std::string(bp::to_string(*direction));
    std::vector<bool> have(bp::kAxisCount, false);
    for (const TargetFit& t : fits) {
      if (const auto a = bp::axis_index(t.target)) {
        model.axes[*a] = to_equation(t);
        have[*a] = true;
      }
    }
    for (std::size_t a = 0; a < bp::kAxisCount; ++a) {
      if (!have[a]) return usage_error("--out needs all six targets X,Y,Z,U,V,W (missing " + std::string(bp::kAxisNames[a]) + ")");
    }
    if (auto saved = model.save(*out); !saved) return usage_error(std::string(saved.error().message()));
  }

  for (const TargetFit& t : fits) {
    if (args.flag("--json")) {
      std::puts(to_json(t, *direction).dump().c_str());
    } else {
      print_table(t, *direction);
    }
  }
  return kExitOk;
}

}  // namespace

#if defined(EDGEPOSE_HAVE_BINPICK_SIM)
int cmd_binpick_render(int argc, char** argv);  // cmd_binpick_render.cpp
#endif

int cmd_binpick(int argc, char** argv) {
  if (argc < 3 || std::strcmp(argv[2], "--help") == 0 || std::strcmp(argv[2], "-h") == 0) {
    std::fprintf(argc < 3 ? stderr : stdout,
                 "usage: edgepose binpick <tool> [options]\n\ntools:\n"
                 "  fit     OLS per pose axis with stepwise AIC selection from a feature table\n"
#if defined(EDGEPOSE_HAVE_BINPICK_SIM)
                 "  render  a simulated cell's images of the block at known poses, with labels and K.yaml\n"
#endif
                 );
    return argc < 3 ? kExitUsage : kExitOk;
  }
  if (std::strcmp(argv[2], "fit") == 0) return cmd_binpick_fit(argc, argv);
#if defined(EDGEPOSE_HAVE_BINPICK_SIM)
  if (std::strcmp(argv[2], "render") == 0) return cmd_binpick_render(argc, argv);
#endif
  std::fprintf(stderr, "edgepose binpick: unknown tool '%s' (edgepose binpick --help lists them)\n", argv[2]);
  return kExitUsage;
}

}  // namespace edgepose::tools
