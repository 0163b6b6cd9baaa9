// SPDX-License-Identifier: Apache-2.0
/// LinearPoseModel: one fitted linear equation per pose axis (X Y Z U V W) of the block from
/// the paper's image variables, its versioned JSON model file, and a fixed-memory predictor.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "edgepose/core/result.hpp"

namespace edgepose::est::binpick {

/// The paper's image variables, in this order everywhere (model file, FeatureVector).
inline constexpr std::size_t kFeatureCount = 12;
inline constexpr std::array<std::string_view, kFeatureCount> kFeatureNames = {
    "mS", "mX", "mY", "mU", "dV1", "dV2", "dW1", "dW2", "dT1", "dT2", "dD1", "dD2"};
/// The pose axes: X, Y, Z in mm, U, V, W in degrees (Epson U/V/W: intrinsic Z-Y'-X'').
inline constexpr std::size_t kAxisCount = 6;
inline constexpr std::array<std::string_view, kAxisCount> kAxisNames = {"X", "Y", "Z", "U", "V", "W"};

/// Index of a name in kFeatureNames / kAxisNames, if it is one.
std::optional<std::size_t> feature_index(std::string_view name) noexcept;
std::optional<std::size_t> axis_index(std::string_view name) noexcept;

using FeatureVector = std::array<double, kFeatureCount>;
using PoseXyzuvw = std::array<double, kAxisCount>;  ///< mm, mm, mm, deg, deg, deg

/// axis = intercept + sum_i coef[i] * feature[terms[i]], with fit statistics for the record.
struct AxisEquation {
  double intercept = 0;
  std::size_t term_count = 0;
  std::array<std::uint8_t, kFeatureCount> terms{};  ///< indices into kFeatureNames, in selection order
  std::array<double, kFeatureCount> coef{};
  std::array<double, kFeatureCount> se{};           ///< standard errors (record only)
  double intercept_se = std::numeric_limits<double>::quiet_NaN();
  double rsquared = std::numeric_limits<double>::quiet_NaN();
  double rsquared_adj = std::numeric_limits<double>::quiet_NaN();
  double aic = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t n = 0;  ///< training rows
};

class LinearPoseModel {
 public:
  /// Version written to and required in the model file's "version".
  static constexpr int kFileVersion = 1;
  static constexpr std::string_view kFileFormat = "edgepose.binpick.linear_pose_model";

  struct Stats {
    std::uint64_t predictions = 0;      ///< successful predict() calls
    std::uint64_t rejected_inputs = 0;  ///< predict() calls refused for a non-finite feature
  };

  std::array<AxisEquation, kAxisCount> axes{};
  std::string selection = "both";  ///< how the terms were chosen (record only)

  /// Evaluates the six equations; no allocation, no throw. Only the features an equation uses
  /// are read. Errors: invalid_argument (a used feature is NaN or infinite; counted).
  core::Result<PoseXyzuvw> predict(const FeatureVector& features) noexcept;
  const Stats& stats() const noexcept { return stats_; }

  /// The model file text (JSON, one object; doubles written to round-trip).
  std::string to_json() const;
  /// Parses a model file. `source` names it in errors. Errors: corrupt_data (not JSON, wrong
  /// types, non-finite numbers, unknown variable, repeated term), unsupported (another format
  /// or version), invalid_config (an axis missing).
  static core::Result<LinearPoseModel> from_json(std::string_view text, const char* source);

  /// File wrappers of the two above (configure time). Errors: also not_found, io_error.
  core::Status save(const std::string& path) const;
  static core::Result<LinearPoseModel> load(const std::string& path);

 private:
  Stats stats_;
};

}  // namespace edgepose::est::binpick
