// SPDX-License-Identifier: Apache-2.0
// edgepose binpick: bin-picking tools. `fit`: OLS per pose axis with stepwise AIC selection
// from a table of the paper's image variables; `train`: the same from labelled images
// (docs/bin-picking-regression.md). `render` and `locate` live in their own files.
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

#if defined(EDGEPOSE_HAVE_BINPICK_VISION)
#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "edgepose/binpick_sim/dataset.hpp"
#include "edgepose/est/bin_picking/block_features.hpp"
#endif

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


#if defined(EDGEPOSE_HAVE_BINPICK_VISION)
constexpr const char* kTrainUsage =
    "usage: edgepose binpick train --images DIR --labels labels.csv --out model.json\n"
    "                              [--select forward|backward|both] [--table-out features.csv]\n\n"
    "Extracts the paper's image variables from every image named in labels.csv (image,X,Y,Z,U,V,W;\n"
    "stage frame, mm and Epson U/V/W degrees), fits one OLS equation per axis with stepwise AIC\n"
    "(default both), prints the per-axis table (MSE, RMSE, MAE, R^2, adjusted R^2, in sample) and the\n"
    "equations, and writes the model file. U labels are taken modulo the block's half-turn symmetry\n"
    "(U + 180 with V, W negated) to the branch of the measured angle mU. Every image in DIR must have a\n"
    "labels row; images without a block are skipped and counted. --table-out writes the feature table\n"
    "(the input of edgepose binpick fit).";

int train_error(const std::string& message) {
  std::fprintf(stderr, "edgepose binpick train: %s\n", message.c_str());
  return kExitUsage;
}

bool is_image_name(const std::string& name) {
  for (const char* ext : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"}) {
    const std::size_t n = std::strlen(ext);
    if (name.size() > n && name.compare(name.size() - n, n, ext) == 0) return true;
  }
  return false;
}

int cmd_binpick_train(int argc, char** argv) {
  const CliArgs args(argc, argv, 3, {"--help"}, {"--images", "--labels", "--out", "--select", "--table-out"});
  if (args.flag("--help")) {
    std::puts(kTrainUsage);
    return kExitOk;
  }
  if (!args.error().empty()) return train_error(args.error());
  if (!args.positionals().empty()) return train_error("unexpected argument '" + args.positionals().front() + "'");
  for (const char* required : {"--images", "--labels", "--out"}) {
    if (!args.option(required)) return train_error(std::string(required) + " is required (edgepose binpick train --help)");
  }
  const auto direction = bp::parse_selection_direction(args.option("--select").value_or("both"));
  if (!direction) return train_error("--select must be forward, backward or both");
  const std::string dir = *args.option("--images");
  const std::string labels_path = *args.option("--labels");

  std::ifstream in(labels_path, std::ios::binary);
  if (!in) return train_error("cannot open " + labels_path);
  std::ostringstream text;
  text << in.rdbuf();
  auto labels = binpick_sim::parse_labels(text.str(), labels_path.c_str());
  if (!labels) return train_error(std::string(labels.error().message()));

  // Every image in the folder must be labelled: an unlabelled one is a mistake, not a skip.
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && is_image_name(entry.path().filename().string())) names.push_back(entry.path().filename().string());
  }
  if (ec) return train_error("cannot list " + dir + ": " + ec.message());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const bool labelled = std::any_of(labels->begin(), labels->end(), [&](const binpick_sim::LabelRow& r) { return r.image == name; });
    if (!labelled) return train_error(labels_path + " has no row for image " + dir + "/" + name + " (label it or move it out)");
  }

  bp::BlockFeatureExtractor extractor;
  std::vector<bp::FeatureVector> features;
  std::vector<binpick_sim::BlockPose> targets;
  std::size_t skipped = 0;
  for (const binpick_sim::LabelRow& row : *labels) {
    const std::string path = dir + "/" + row.image;
    // allocation boundary: imread decodes into a fresh image (training runs off the real-time path).
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) return train_error("cannot read image " + path + " (missing, truncated or not an image)");
    if (features.empty() && skipped == 0) {
      bp::BlockFeatureConfig config;
      config.image_width = image.cols;
      config.image_height = image.rows;
      if (auto ok = extractor.configure(config); !ok) return train_error(std::string(ok.error().message()));
    }
    auto f = extractor.extract(image);
    if (!f) return train_error(path + ": " + std::string(f.error().message()) + " (all images must have the size of the first)");
    if (!f->found()) {
      std::fprintf(stderr, "edgepose binpick train: %s: no block (%s), skipped\n", path.c_str(), bp::to_string(f->outcome));
      ++skipped;
      continue;
    }
    // U modulo the half-turn symmetry, on the branch of the measured angle.
    binpick_sim::BlockPose pose = row.pose;
    const double mu = f->values[3];
    while (pose.u_deg - mu > 90.0 || mu - pose.u_deg >= 90.0) {
      pose.u_deg += pose.u_deg > mu ? -180.0 : 180.0;
      pose.v_deg = -pose.v_deg;
      pose.w_deg = -pose.w_deg;
    }
    features.push_back(f->values);
    targets.push_back(pose);
  }
  const auto n = static_cast<Eigen::Index>(features.size());
  if (n < static_cast<Eigen::Index>(bp::kFeatureCount + 2)) {
    return train_error("only " + std::to_string(n) + " images with a block; the fit needs at least " + std::to_string(bp::kFeatureCount + 2));
  }
  Eigen::MatrixXd X(n, static_cast<Eigen::Index>(bp::kFeatureCount));
  Eigen::MatrixXd Y(n, static_cast<Eigen::Index>(bp::kAxisCount));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& f = features[static_cast<std::size_t>(i)];
    const auto& p = targets[static_cast<std::size_t>(i)];
    for (std::size_t c = 0; c < bp::kFeatureCount; ++c) X(i, static_cast<Eigen::Index>(c)) = f[c];
    const double y[6] = {p.x_mm, p.y_mm, p.z_mm, p.u_deg, p.v_deg, p.w_deg};
    for (Eigen::Index a = 0; a < 6; ++a) Y(i, a) = y[a];
  }
  if (const auto table_out = args.option("--table-out")) {
    std::ofstream t(*table_out);
    for (std::size_t c = 0; c < bp::kFeatureCount; ++c) t << bp::kFeatureNames[c] << ",";
    t << "X,Y,Z,U,V,W\n";
    char buf[40];
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index c = 0; c < X.cols() + Y.cols(); ++c) {
        std::snprintf(buf, sizeof buf, "%.17g", c < X.cols() ? X(i, c) : Y(i, c - X.cols()));
        t << buf << (c + 1 < X.cols() + Y.cols() ? "," : "\n");
      }
    }
    if (!t) return train_error("cannot write " + *table_out);
  }

  std::vector<std::string> names_v(bp::kFeatureNames.begin(), bp::kFeatureNames.end());
  bp::LinearPoseModel model;
  model.selection = std::string(bp::to_string(*direction));
  std::printf("edgepose binpick train: %lld images with a block, %zu skipped, %s selection\n\n",
              static_cast<long long>(n), skipped, model.selection.c_str());
  std::printf("%-4s %-5s %12s %10s %10s %10s %10s\n", "axis", "unit", "MSE", "RMSE", "MAE", "R^2", "adj R^2");
  std::vector<std::string> equations;
  for (std::size_t a = 0; a < bp::kAxisCount; ++a) {
    const Eigen::VectorXd y = Y.col(static_cast<Eigen::Index>(a));
    auto result = bp::select_stepwise_aic(y, X, *direction, &names_v);
    if (!result) return train_error("axis " + std::string(bp::kAxisNames[a]) + ": " + std::string(result.error().message()));
    const TargetFit t{std::string(bp::kAxisNames[a]), names_v, std::move(*result)};
    model.axes[a] = to_equation(t);
    const bp::OlsFit& f = t.result.fit;
    const double mse = f.ssr / static_cast<double>(f.n);
    // MAE from the residuals of the selected model.
    Eigen::MatrixXd design(n, static_cast<Eigen::Index>(t.result.selected.size()) + 1);
    design.col(0).setOnes();
    for (std::size_t k = 0; k < t.result.selected.size(); ++k) design.col(static_cast<Eigen::Index>(k) + 1) = X.col(static_cast<Eigen::Index>(t.result.selected[k]));
    const double mae = (y - design * f.params).cwiseAbs().mean();
    std::printf("%-4s %-5s %12.6g %10.4f %10.4f %10.6f %10.6f\n", bp::kAxisNames[a].data(), a < 3 ? "mm" : "deg", mse,
                std::sqrt(mse), mae, f.rsquared, f.rsquared_adj);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", f.params(0));
    std::string eq = std::string(bp::kAxisNames[a]) + " = " + buf;
    for (std::size_t k = 0; k < t.result.selected.size(); ++k) {
      const double c = f.params(static_cast<Eigen::Index>(k) + 1);
      std::snprintf(buf, sizeof buf, " %c %.10g*", c < 0 ? '-' : '+', std::abs(c));
      eq += buf + names_v[t.result.selected[k]];
    }
    equations.push_back(eq);
  }
  std::printf("\n");
  for (const std::string& eq : equations) std::printf("%s\n", eq.c_str());
  if (auto saved = model.save(*args.option("--out")); !saved) return train_error(std::string(saved.error().message()));
  return kExitOk;
}
#endif

}  // namespace

#if defined(EDGEPOSE_HAVE_BINPICK_VISION)
int cmd_binpick_locate(int argc, char** argv);  // cmd_binpick_locate.cpp
#endif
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
#if defined(EDGEPOSE_HAVE_BINPICK_VISION)
                 "  train   image variables from labelled images -> per-axis OLS model file\n"
                 "  locate  block poses in images (--method regression)\n"
#endif
                 );
    return argc < 3 ? kExitUsage : kExitOk;
  }
  if (std::strcmp(argv[2], "fit") == 0) return cmd_binpick_fit(argc, argv);
#if defined(EDGEPOSE_HAVE_BINPICK_SIM)
  if (std::strcmp(argv[2], "render") == 0) return cmd_binpick_render(argc, argv);
#endif
#if defined(EDGEPOSE_HAVE_BINPICK_VISION)
  if (std::strcmp(argv[2], "train") == 0) return cmd_binpick_train(argc, argv);
  if (std::strcmp(argv[2], "locate") == 0) return cmd_binpick_locate(argc, argv);
#endif
  std::fprintf(stderr, "edgepose binpick: unknown tool '%s' (edgepose binpick --help lists them)\n", argv[2]);
  return kExitUsage;
}

}  // namespace edgepose::tools
