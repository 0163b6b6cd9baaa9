// SPDX-License-Identifier: Apache-2.0
/// FeatureTable: a numeric CSV table (header row of column names, one sample per row) for training.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/core/result.hpp"

namespace edgepose::est::binpick {

struct FeatureTable {
  std::vector<std::string> columns;  ///< header names, in file order
  Eigen::MatrixXd values;            ///< rows x columns

  std::optional<std::size_t> column(std::string_view name) const noexcept;
};

/// Parses CSV text: a header of unique, non-empty names, then rows of the same number of
/// comma-separated finite decimal numbers (surrounding spaces and a trailing CR allowed, empty
/// lines skipped; no quoting). `source` names the file in errors, which give its 1-based line
/// and the column. Errors: corrupt_data (empty file, bad header, ragged row, not a number, not
/// finite), truncated (a header but no rows).
core::Result<FeatureTable> parse_feature_table(std::string_view text, const char* source);

}  // namespace edgepose::est::binpick
