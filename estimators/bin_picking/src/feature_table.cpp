// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/bin_picking/feature_table.hpp"

#include <charconv>
#include <cmath>

namespace edgepose::est::binpick {
namespace {

constexpr const char* kWhere = "feature_table";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace

std::optional<std::size_t> FeatureTable::column(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  return std::nullopt;
}

core::Result<FeatureTable> parse_feature_table(std::string_view text, const char* source) {
  FeatureTable table;
  std::vector<double> cells;
  std::size_t line_no = 0;
  std::size_t rows = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string_view> fields = split(line);
    if (table.columns.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty()) {
          return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %zu, column %zu: empty column name",
                                             source, line_no, c + 1));
        }
        for (std::size_t p = 0; p < c; ++p) {
          if (fields[p] == fields[c]) {
            return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                               "%s line %zu, column %zu: column name '%.*s' repeated", source, line_no,
                                               c + 1, static_cast<int>(fields[c].size()), fields[c].data()));
          }
        }
        table.columns.emplace_back(fields[c]);
      }
      continue;
    }
    if (fields.size() < table.columns.size()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s line %zu: %zu fields, the header has %zu (column %zu '%s' is missing)",
                                         source, line_no, fields.size(), table.columns.size(), fields.size() + 1,
                                         table.columns[fields.size()].c_str()));
    }
    if (fields.size() > table.columns.size()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s line %zu: %zu fields, the header has %zu (column %zu has no name)", source,
                                         line_no, fields.size(), table.columns.size(), table.columns.size() + 1));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      double v = 0;
      const char* first = f.data();
      if (!f.empty() && f.front() == '+') ++first;  // from_chars takes no leading '+'
      const auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v)) {
        return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                           "%s line %zu, column %zu (%s): '%.*s' is not a finite number", source,
                                           line_no, c + 1, table.columns[c].c_str(), static_cast<int>(std::min<std::size_t>(f.size(), 40)),
                                           f.data()));
      }
      cells.push_back(v);
    }
    ++rows;
  }
  if (table.columns.empty()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: empty (expected a header line)", source));
  }
  if (rows == 0) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere, "%s: a header but no data rows", source));
  }
  const auto cols = static_cast<Eigen::Index>(table.columns.size());
  table.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      cells.data(), static_cast<Eigen::Index>(rows), cols);
  return table;
}

}  // namespace edgepose::est::binpick
