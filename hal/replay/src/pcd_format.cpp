// SPDX-License-Identifier: Apache-2.0
/// PCD (Point Cloud Library) parser: the text header, then ascii, binary or binary_compressed data.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "cloud_formats.hpp"
#include "lzf.hpp"
#include "text_scanner.hpp"

namespace edgepose::hal::replay::detail {

namespace {

constexpr const char* kWhere = "pcd_format";
constexpr std::size_t kMaxFields = 64;
// Bounds COUNT so that the record size cannot overflow; real files use at most a few hundred.
constexpr std::uint64_t kMaxCount = 1U << 20;
// Long tokens are cut in messages so the path still fits the error's fixed detail buffer.
constexpr int kQuoteChars = 24;

enum class DataKind : std::uint8_t { ascii, binary, binary_compressed };

struct Field {
  std::string_view name;
  std::uint64_t size = 0;
  char type = 0;
  std::uint64_t count = 1;
  ScalarType scalar = ScalarType::f32;
  std::size_t offset = 0;  ///< bytes from the start of a record (row-major layout)
  Role role = Role::none;
};

struct Header {
  std::array<Field, kMaxFields> fields{};
  std::size_t field_count = 0;
  std::size_t size_values = 0;
  std::size_t type_values = 0;
  std::size_t count_values = 0;
  bool has_count = false;
  bool has_width = false;
  bool has_height = false;
  bool has_points = false;
  bool has_data = false;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  DataKind data = DataKind::ascii;
  std::size_t record_size = 0;
  std::array<int, kRoleCount> role_field{};  ///< index into fields, -1 when absent
};

int quote_len(std::string_view s) noexcept {
  return static_cast<int>(std::min<std::size_t>(s.size(), kQuoteChars));
}

tl::unexpected<core::Error> corrupt(const char* path, std::size_t line, const char* what,
                                    std::string_view token) noexcept {
  return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: header line %zu: %s '%.*s'", path,
                                     line, what, quote_len(token), token.data()));
}

bool scalar_from(char type, std::uint64_t size, ScalarType& scalar) noexcept {
  switch (type) {
    case 'F':
      if (size == 4) scalar = ScalarType::f32;
      else if (size == 8) scalar = ScalarType::f64;
      else return false;
      return true;
    case 'I':
    case 'U': {
      const bool u = type == 'U';
      if (size == 1) scalar = u ? ScalarType::u8 : ScalarType::i8;
      else if (size == 2) scalar = u ? ScalarType::u16 : ScalarType::i16;
      else if (size == 4) scalar = u ? ScalarType::u32 : ScalarType::i32;
      else if (size == 8) scalar = u ? ScalarType::u64 : ScalarType::i64;
      else return false;
      return true;
    }
    default: return false;
  }
}

/// Reads one "KEYWORD n" line's number.
core::Status read_single_uint(LineTokens& tokens, std::uint64_t& value, const char* path, std::size_t line,
                              std::string_view keyword) noexcept {
  std::string_view token;
  if (!tokens.next(token) || !parse_uint(token, value)) {
    return corrupt(path, line, "expects one non-negative integer after", keyword);
  }
  if (tokens.next(token)) return corrupt(path, line, "has an extra value", token);
  return {};
}

/// Reads the per-field values of a SIZE, TYPE or COUNT line into the field table.
core::Status read_field_values(LineTokens& tokens, Header& header, std::string_view keyword, std::size_t& n,
                               const char* path, std::size_t line) noexcept {
  std::string_view token;
  n = 0;
  while (tokens.next(token)) {
    if (n == kMaxFields) {
      return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: %.*s has more than %zu values",
                                         path, quote_len(keyword), keyword.data(), kMaxFields));
    }
    Field& field = header.fields[n++];
    if (keyword == "TYPE") {
      if (token.size() != 1) return corrupt(path, line, "TYPE must be F, I or U, not", token);
      field.type = token.front();
      continue;
    }
    std::uint64_t value = 0;
    if (!parse_uint(token, value)) return corrupt(path, line, "expects integers, got", token);
    if (keyword == "SIZE") {
      field.size = value;
    } else {
      field.count = value;
    }
  }
  return {};
}

core::Status check_value_count(const char* keyword, std::size_t n, std::size_t fields, const char* path) noexcept {
  if (n == fields) return {};
  return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s has %zu values but FIELDS names %zu",
                                     path, keyword, n, fields));
}

core::Status read_header(TextScanner& scanner, Header& header, const char* path) noexcept {
  std::string_view line;
  while (!header.has_data && scanner.next_line(line)) {
    LineTokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword) || keyword.front() == '#') continue;
    const std::size_t n = scanner.line_number();
    if (keyword == "VERSION" || keyword == "VIEWPOINT") continue;  // nothing here changes the points
    if (keyword == "FIELDS") {
      std::string_view name;
      while (tokens.next(name)) {
        if (header.field_count == kMaxFields) {
          return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: more than %zu FIELDS", path,
                                             kMaxFields));
        }
        header.fields[header.field_count++].name = name;
      }
    } else if (keyword == "SIZE") {
      EDGEPOSE_TRY(read_field_values(tokens, header, keyword, header.size_values, path, n));
    } else if (keyword == "TYPE") {
      EDGEPOSE_TRY(read_field_values(tokens, header, keyword, header.type_values, path, n));
    } else if (keyword == "COUNT") {
      header.has_count = true;
      EDGEPOSE_TRY(read_field_values(tokens, header, keyword, header.count_values, path, n));
    } else if (keyword == "WIDTH") {
      header.has_width = true;
      EDGEPOSE_TRY(read_single_uint(tokens, header.width, path, n, keyword));
    } else if (keyword == "HEIGHT") {
      header.has_height = true;
      EDGEPOSE_TRY(read_single_uint(tokens, header.height, path, n, keyword));
    } else if (keyword == "POINTS") {
      header.has_points = true;
      EDGEPOSE_TRY(read_single_uint(tokens, header.points, path, n, keyword));
    } else if (keyword == "DATA") {
      std::string_view kind;
      if (!tokens.next(kind)) return corrupt(path, n, "names no data type after", keyword);
      if (kind == "ascii") {
        header.data = DataKind::ascii;
      } else if (kind == "binary") {
        header.data = DataKind::binary;
      } else if (kind == "binary_compressed") {
        header.data = DataKind::binary_compressed;
      } else {
        return core::fail(core::make_error(core::Errc::unsupported, kWhere,
                                           "%s: DATA '%.*s' is not ascii, binary or binary_compressed", path,
                                           quote_len(kind), kind.data()));
      }
      header.has_data = true;
    } else {
      return corrupt(path, n, "is not a PCD header keyword:", keyword);
    }
  }
  if (!header.has_data) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: no DATA line (not a PCD file, or the header is cut)", path));
  }
  return {};
}

core::Status validate_header(Header& header, const char* path) noexcept {
  if (header.field_count == 0) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: header has no FIELDS line", path));
  }
  EDGEPOSE_TRY(check_value_count("SIZE", header.size_values, header.field_count, path));
  EDGEPOSE_TRY(check_value_count("TYPE", header.type_values, header.field_count, path));
  if (header.has_count) EDGEPOSE_TRY(check_value_count("COUNT", header.count_values, header.field_count, path));
  if (!header.has_width) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: header has no WIDTH line", path));
  }
  if (header.height != 0 && header.width > std::numeric_limits<std::uint64_t>::max() / header.height) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: WIDTH x HEIGHT overflows", path));
  }
  const std::uint64_t grid = header.width * header.height;
  if (!header.has_points) {
    header.points = grid;
  } else if (header.points != grid) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: POINTS %llu but WIDTH x HEIGHT = %llu x %llu = %llu", path,
                                       static_cast<unsigned long long>(header.points),
                                       static_cast<unsigned long long>(header.width),
                                       static_cast<unsigned long long>(header.height),
                                       static_cast<unsigned long long>(grid)));
  }

  header.role_field.fill(-1);
  std::size_t offset = 0;
  for (std::size_t i = 0; i < header.field_count; ++i) {
    Field& field = header.fields[i];
    if (!scalar_from(field.type, field.size, field.scalar)) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s: field '%.*s' has TYPE %c SIZE %llu, not a PCD number type", path,
                                         quote_len(field.name), field.name.data(), field.type ? field.type : '?',
                                         static_cast<unsigned long long>(field.size)));
    }
    if (field.count == 0 || field.count > kMaxCount) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: field '%.*s' has COUNT %llu",
                                         path, quote_len(field.name), field.name.data(),
                                         static_cast<unsigned long long>(field.count)));
    }
    field.offset = offset;
    offset += field.size * field.count;
    field.role = role_from_name(field.name);
    if (field.role != Role::none && header.role_field[static_cast<std::size_t>(field.role)] < 0) {
      header.role_field[static_cast<std::size_t>(field.role)] = static_cast<int>(i);
    }
  }
  header.record_size = offset;

  constexpr std::array<Role, 3> kXyz{Role::x, Role::y, Role::z};
  constexpr std::array<const char*, 3> kXyzNames{"x", "y", "z"};
  for (std::size_t k = 0; k < kXyz.size(); ++k) {
    const int index = header.role_field[static_cast<std::size_t>(kXyz[k])];
    if (index < 0) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: FIELDS has no '%s' (%zu fields)",
                                         path, kXyzNames[k], header.field_count));
    }
    if (!is_float(header.fields[static_cast<std::size_t>(index)].scalar)) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s: field '%s' must be TYPE F SIZE 4 or 8", path, kXyzNames[k]));
    }
  }
  if (header.points > std::numeric_limits<std::size_t>::max() / header.record_size) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: POINTS %llu of %zu bytes overflows memory sizes", path,
                                       static_cast<unsigned long long>(header.points), header.record_size));
  }
  return {};
}

std::array<bool, kRoleCount> roles_present(const Header& header) noexcept {
  std::array<bool, kRoleCount> present{};
  for (std::size_t r = 0; r < kRoleCount; ++r) present[r] = header.role_field[r] >= 0;
  return present;
}

/// Where each role's first value lives: point i's value is at base + i * stride.
struct Column {
  const std::byte* base = nullptr;
  std::size_t stride = 0;
  ScalarType scalar = ScalarType::f32;
  double scale = 1.0;
};

void extract_columns(const std::array<Column, kRoleCount>& columns, std::size_t points, PointSink& sink) noexcept {
  for (std::size_t i = 0; i < points; ++i) {
    RoleValues values{};
    for (std::size_t r = 0; r < kRoleCount; ++r) {
      const Column& c = columns[r];
      if (c.base != nullptr) values[r] = load_scalar(c.base + i * c.stride, c.scalar, false) * c.scale;
    }
    sink.add(values);
  }
}

core::Status parse_ascii(TextScanner& scanner, const Header& header, PointSink& sink, const char* path) noexcept {
  std::size_t values_per_point = 0;
  for (std::size_t f = 0; f < header.field_count; ++f) values_per_point += header.fields[f].count;
  std::string_view line;
  for (std::size_t i = 0; i < header.points; ++i) {
    LineTokens tokens(line);
    std::string_view token;
    bool row_found = false;
    while (!row_found && scanner.next_line(line)) {
      tokens = LineTokens(line);
      row_found = tokens.next(token);  // blank lines carry no point
    }
    if (!row_found) {
      return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                         "%s: header says %llu points but the ascii data ends after %zu rows", path,
                                         static_cast<unsigned long long>(header.points), i));
    }

    RoleValues values{};
    std::size_t seen = 0;
    for (std::size_t f = 0; f < header.field_count; ++f) {
      const Field& field = header.fields[f];
      for (std::uint64_t c = 0; c < field.count; ++c) {
        if (seen > 0 && !tokens.next(token)) {
          return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                             "%s: line %zu has %zu values, header says %zu per point", path,
                                             scanner.line_number(), seen, values_per_point));
        }
        ++seen;
        double value = 0.0;
        if (!parse_double(token, value)) {
          return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                             "%s: line %zu: '%.*s' in field '%.*s' is not a number", path,
                                             scanner.line_number(), quote_len(token), token.data(),
                                             quote_len(field.name), field.name.data()));
        }
        if (c == 0 && field.role != Role::none &&
            header.role_field[static_cast<std::size_t>(field.role)] == static_cast<int>(f)) {
          values[static_cast<std::size_t>(field.role)] = value * time_scale_to_s(field.name, field.scalar);
        }
      }
    }
    if (tokens.next(token)) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                         "%s: line %zu has more than the %zu values per point the header says",
                                         path, scanner.line_number(), values_per_point));
    }
    sink.add(values);
  }
  return {};
}

core::Status parse_binary(std::span<const std::byte> data, const Header& header, PointSink& sink,
                          const char* path) noexcept {
  const std::size_t points = static_cast<std::size_t>(header.points);
  if (data.size() / header.record_size < points) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                       "%s: header says %zu points of %zu bytes but only %zu data bytes follow",
                                       path, points, header.record_size, data.size()));
  }
  std::array<Column, kRoleCount> columns{};
  for (std::size_t r = 0; r < kRoleCount; ++r) {
    if (header.role_field[r] < 0) continue;
    const Field& field = header.fields[static_cast<std::size_t>(header.role_field[r])];
    columns[r] = {data.data() + field.offset, header.record_size, field.scalar,
                  time_scale_to_s(field.name, field.scalar)};
  }
  extract_columns(columns, points, sink);
  return {};
}

std::uint32_t load_u32_le(const std::byte* at) noexcept {
  return static_cast<std::uint32_t>(load_scalar(at, ScalarType::u32, false));
}

const char* lzf_reason(LzfStatus status) noexcept {
  switch (status) {
    case LzfStatus::ok: return "ok";
    case LzfStatus::input_truncated: return "a chunk runs past the compressed block";
    case LzfStatus::output_full: return "expands past the uncompressed size";
    case LzfStatus::bad_reference: return "a back reference points before the start";
  }
  return "unknown";
}

core::Status parse_compressed(std::span<const std::byte> data, const Header& header, std::span<std::byte> scratch,
                              PointSink& sink, const char* path) noexcept {
  constexpr std::size_t kSizesBytes = 2 * sizeof(std::uint32_t);
  if (data.size() < kSizesBytes) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                       "%s: binary_compressed data has %zu bytes, less than its %zu-byte size header",
                                       path, data.size(), kSizesBytes));
  }
  const std::size_t compressed = load_u32_le(data.data());
  const std::size_t uncompressed = load_u32_le(data.data() + sizeof(std::uint32_t));
  const std::size_t points = static_cast<std::size_t>(header.points);
  const std::size_t expected = points * header.record_size;
  if (data.size() - kSizesBytes < compressed) {
    return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                       "%s: compressed block is %zu bytes but only %zu follow", path, compressed,
                                       data.size() - kSizesBytes));
  }
  if (uncompressed != expected) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: uncompressed size %zu but header says %zu points of %zu bytes", path,
                                       uncompressed, points, header.record_size));
  }
  if (scratch.size() < uncompressed) {
    return core::fail(core::make_error(core::Errc::overflow, kWhere,
                                       "%s: scratch holds %zu bytes, binary_compressed data needs %zu", path,
                                       scratch.size(), uncompressed));
  }
  const LzfResult lzf = lzf_decompress(data.subspan(kSizesBytes, compressed), scratch.first(uncompressed));
  if (lzf.status != LzfStatus::ok) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: LZF data at byte %zu: %s", path,
                                       lzf.input_offset, lzf_reason(lzf.status)));
  }
  if (lzf.bytes_written != uncompressed) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: LZF data expands to %zu bytes, header says %zu", path, lzf.bytes_written,
                                       uncompressed));
  }
  // The compressed layout is by field: every point's x, then every point's y, ...
  std::array<Column, kRoleCount> columns{};
  for (std::size_t r = 0; r < kRoleCount; ++r) {
    if (header.role_field[r] < 0) continue;
    const Field& field = header.fields[static_cast<std::size_t>(header.role_field[r])];
    columns[r] = {scratch.data() + points * field.offset, static_cast<std::size_t>(field.size * field.count),
                  field.scalar, time_scale_to_s(field.name, field.scalar)};
  }
  extract_columns(columns, points, sink);
  return {};
}

}  // namespace

core::Result<CloudParseResult> parse_pcd(std::span<const std::byte> bytes, std::span<core::Point> out,
                                         std::span<std::byte> scratch, const char* path) noexcept {
  if (bytes.empty()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: empty file, no PCD header", path));
  }
  TextScanner scanner(bytes);
  Header header;
  EDGEPOSE_TRY(read_header(scanner, header, path));
  EDGEPOSE_TRY(validate_header(header, path));

  CloudParseResult result;
  result.points_in_file = static_cast<std::size_t>(header.points);
  result.fields = fields_from_roles(roles_present(header));
  if (header.points == 0) return result;

  PointSink sink(out, result);
  const std::span<const std::byte> data = bytes.subspan(scanner.offset());
  switch (header.data) {
    case DataKind::ascii: EDGEPOSE_TRY(parse_ascii(scanner, header, sink, path)); break;
    case DataKind::binary: EDGEPOSE_TRY(parse_binary(data, header, sink, path)); break;
    case DataKind::binary_compressed: EDGEPOSE_TRY(parse_compressed(data, header, scratch, sink, path)); break;
  }
  return result;
}

}  // namespace edgepose::hal::replay::detail
