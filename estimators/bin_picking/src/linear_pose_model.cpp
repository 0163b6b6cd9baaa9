// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/bin_picking/linear_pose_model.hpp"

#include <cerrno>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace edgepose::est::binpick {
namespace {

using nlohmann::json;
constexpr const char* kWhere = "linear_pose_model";

core::Error corrupt(const char* source, const std::string& what) {
  return core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", source, what.c_str());
}

// A finite number at `key` of `object`, or an error naming the path.
core::Result<double> number_at(const json& object, const char* key, const char* source, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    return core::fail(corrupt(source, path + "." + key + " must be a finite number"));
  }
  return it->get<double>();
}

// Record-only statistics: absent or null reads as NaN.
double optional_number(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::optional<std::size_t> feature_index(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kFeatureCount; ++i) {
    if (kFeatureNames[i] == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> axis_index(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    if (kAxisNames[i] == name) return i;
  }
  return std::nullopt;
}

core::Result<PoseXyzuvw> LinearPoseModel::predict(const FeatureVector& features) noexcept {
  PoseXyzuvw pose{};
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const AxisEquation& eq = axes[a];
    double value = eq.intercept;
    for (std::size_t i = 0; i < eq.term_count; ++i) {
      const double f = features[eq.terms[i]];
      if (!std::isfinite(f)) {
        ++stats_.rejected_inputs;
        return core::fail(core::make_error(core::Errc::invalid_argument, kWhere, "feature %.*s is not finite",
                                           static_cast<int>(kFeatureNames[eq.terms[i]].size()),
                                           kFeatureNames[eq.terms[i]].data()));
      }
      value += eq.coef[i] * f;
    }
    pose[a] = value;
  }
  ++stats_.predictions;
  return pose;
}

std::string LinearPoseModel::to_json() const {
  json file;
  file["format"] = kFileFormat;
  file["version"] = kFileVersion;
  file["selection"] = selection;
  file["units"] = {{"X", "mm"}, {"Y", "mm"}, {"Z", "mm"}, {"U", "deg"}, {"V", "deg"}, {"W", "deg"}};
  json out_axes = json::object();
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const AxisEquation& eq = axes[a];
    json terms = json::array();
    for (std::size_t i = 0; i < eq.term_count; ++i) {
      terms.push_back({{"variable", kFeatureNames[eq.terms[i]]}, {"coef", eq.coef[i]}, {"se", number_or_null(eq.se[i])}});
    }
    out_axes[std::string(kAxisNames[a])] = {{"intercept", eq.intercept}, {"intercept_se", number_or_null(eq.intercept_se)},
                                            {"terms", terms}, {"r2", number_or_null(eq.rsquared)},
                                            {"adj_r2", number_or_null(eq.rsquared_adj)}, {"aic", number_or_null(eq.aic)},
                                            {"n", eq.n}};
  }
  file["axes"] = out_axes;
  return file.dump(2) + "\n";
}

core::Result<LinearPoseModel> LinearPoseModel::from_json(std::string_view text, const char* source) {
  const json file = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (file.is_discarded() || !file.is_object()) return core::fail(corrupt(source, "not a JSON object"));
  const auto format = file.find("format");
  if (format == file.end() || !format->is_string() || format->get<std::string>() != kFileFormat) {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: \"format\" is not \"%.*s\"", source,
                                       static_cast<int>(kFileFormat.size()), kFileFormat.data()));
  }
  const auto version = file.find("version");
  if (version == file.end() || !version->is_number_integer() || version->get<int>() != kFileVersion) {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere,
                                       "%s: model file version %s, this build reads version %d (refit with "
                                       "edgepose binpick fit --out)",
                                       source, version == file.end() ? "missing" : version->dump().c_str(), kFileVersion));
  }
  const auto axes_it = file.find("axes");
  if (axes_it == file.end() || !axes_it->is_object()) return core::fail(corrupt(source, "\"axes\" must be an object"));

  LinearPoseModel model;
  if (const auto sel = file.find("selection"); sel != file.end() && sel->is_string()) model.selection = *sel;
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const std::string axis_name(kAxisNames[a]);
    const auto ax = axes_it->find(axis_name);
    if (ax == axes_it->end()) {
      return core::fail(core::make_error(core::Errc::invalid_config, kWhere,
                                         "%s: axis %s missing (a model needs all of X Y Z U V W)", source,
                                         axis_name.c_str()));
    }
    if (!ax->is_object()) return core::fail(corrupt(source, "axes." + axis_name + " must be an object"));
    AxisEquation& eq = model.axes[a];
    auto intercept = number_at(*ax, "intercept", source, "axes." + axis_name);
    if (!intercept) return core::fail(intercept.error());
    eq.intercept = *intercept;
    const auto terms = ax->find("terms");
    if (terms == ax->end() || !terms->is_array() || terms->size() > kFeatureCount) {
      return core::fail(corrupt(source, "axes." + axis_name + ".terms must be a list of at most 12 terms"));
    }
    for (const json& term : *terms) {
      const std::string path = "axes." + axis_name + ".terms[" + std::to_string(eq.term_count) + "]";
      const auto var = term.is_object() ? term.find("variable") : term.end();
      if (!term.is_object() || var == term.end() || !var->is_string()) {
        return core::fail(corrupt(source, path + ".variable must be a string"));
      }
      const auto f = feature_index(var->get<std::string>());
      if (!f) return core::fail(corrupt(source, path + ": unknown variable '" + var->get<std::string>() + "'"));
      for (std::size_t i = 0; i < eq.term_count; ++i) {
        if (eq.terms[i] == *f) return core::fail(corrupt(source, path + ": variable repeated"));
      }
      auto coef = number_at(term, "coef", source, path);
      if (!coef) return core::fail(coef.error());
      eq.terms[eq.term_count] = static_cast<std::uint8_t>(*f);
      eq.coef[eq.term_count] = *coef;
      eq.se[eq.term_count] = optional_number(term, "se");
      ++eq.term_count;
    }
    eq.intercept_se = optional_number(*ax, "intercept_se");
    eq.rsquared = optional_number(*ax, "r2");
    eq.rsquared_adj = optional_number(*ax, "adj_r2");
    eq.aic = optional_number(*ax, "aic");
    if (const auto n = ax->find("n"); n != ax->end() && n->is_number_unsigned()) eq.n = *n;
  }
  return model;
}

core::Status LinearPoseModel::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << to_json();
  if (!out) return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "cannot write %s", path.c_str()));
  return {};
}

core::Result<LinearPoseModel> LinearPoseModel::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::fail(core::make_sys_error(core::Errc::not_found, errno, kWhere, "cannot open %s", path.c_str()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "cannot read %s", path.c_str()));
  return from_json(text.str(), path.c_str());
}

}  // namespace edgepose::est::binpick
