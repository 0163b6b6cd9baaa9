// SPDX-License-Identifier: Apache-2.0
/// PLY parser: the header's elements and properties, then the vertex element's points.
#include <algorithm>
#include <cstdint>

#include "cloud_formats.hpp"
#include "text_scanner.hpp"

namespace edgepose::hal::replay::detail {

namespace {

constexpr const char* kWhere = "ply_format";
constexpr std::size_t kMaxElements = 16;
constexpr std::size_t kMaxProperties = 64;
constexpr int kQuoteChars = 24;  // keeps quoted tokens short enough for the path to fit

enum class Encoding : std::uint8_t { ascii, binary_le, binary_be };

struct Property {
  std::string_view name;
  ScalarType type = ScalarType::f32;  ///< the item type for lists
  bool is_list = false;
  ScalarType count_type = ScalarType::u8;
  Role role = Role::none;
  double scale = 1.0;  ///< to seconds, for the time role
};

struct Element {
  std::string_view name;
  std::uint64_t count = 0;
  std::size_t first_property = 0;
  std::size_t property_count = 0;
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::array<Element, kMaxElements> elements{};
  std::size_t element_count = 0;
  std::array<Property, kMaxProperties> properties{};
  std::size_t property_count = 0;
  std::size_t vertex = 0;  ///< index of the vertex element
  std::array<bool, kRoleCount> present{};
};

int quote_len(std::string_view s) noexcept {
  return static_cast<int>(std::min<std::size_t>(s.size(), kQuoteChars));
}

tl::unexpected<core::Error> corrupt(const char* path, std::size_t line, const char* what,
                                    std::string_view token) noexcept {
  return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: header line %zu: %s '%.*s'", path,
                                     line, what, quote_len(token), token.data()));
}

bool scalar_from_name(std::string_view name, ScalarType& type) noexcept {
  struct Alias {
    std::string_view name;
    std::string_view sized_name;
    ScalarType type;
  };
  constexpr std::array<Alias, 8> kTypes{{
      {"char", "int8", ScalarType::i8},
      {"uchar", "uint8", ScalarType::u8},
      {"short", "int16", ScalarType::i16},
      {"ushort", "uint16", ScalarType::u16},
      {"int", "int32", ScalarType::i32},
      {"uint", "uint32", ScalarType::u32},
      {"float", "float32", ScalarType::f32},
      {"double", "float64", ScalarType::f64},
  }};
  for (const Alias& alias : kTypes) {
    if (name == alias.name || name == alias.sized_name) {
      type = alias.type;
      return true;
    }
  }
  return false;
}

core::Status read_format(std::string_view line, std::size_t n, Header& header, const char* path) noexcept {
  LineTokens tokens(line);
  std::string_view keyword;
  std::string_view encoding;
  std::string_view version;
  if (!tokens.next(keyword) || keyword != "format" || !tokens.next(encoding) || !tokens.next(version)) {
    return corrupt(path, n, "expected 'format <encoding> 1.0', got", line);
  }
  if (encoding == "ascii") {
    header.encoding = Encoding::ascii;
  } else if (encoding == "binary_little_endian") {
    header.encoding = Encoding::binary_le;
  } else if (encoding == "binary_big_endian") {
    header.encoding = Encoding::binary_be;
  } else {
    return corrupt(path, n, "unknown format", encoding);
  }
  if (version != "1.0") {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: PLY version '%.*s', only 1.0 is known",
                                       path, quote_len(version), version.data()));
  }
  return {};
}

core::Status read_element(LineTokens& tokens, std::size_t n, Header& header, const char* path) noexcept {
  std::string_view name;
  std::string_view count;
  std::uint64_t value = 0;
  if (!tokens.next(name) || !tokens.next(count) || !parse_uint(count, value)) {
    return corrupt(path, n, "expected 'element <name> <count>', got", tokens.rest());
  }
  if (header.element_count == kMaxElements) {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: more than %zu elements", path,
                                       kMaxElements));
  }
  header.elements[header.element_count++] = {name, value, header.property_count, 0};
  return {};
}

core::Status read_property(LineTokens& tokens, std::size_t n, Header& header, const char* path) noexcept {
  if (header.element_count == 0) return corrupt(path, n, "property before any element:", tokens.rest());
  if (header.property_count == kMaxProperties) {
    return core::fail(core::make_error(core::Errc::unsupported, kWhere, "%s: more than %zu properties", path,
                                       kMaxProperties));
  }
  Property property;
  std::string_view type;
  if (!tokens.next(type)) return corrupt(path, n, "property has no type", type);
  if (type == "list") {
    property.is_list = true;
    std::string_view count_type;
    if (!tokens.next(count_type) || !tokens.next(type)) return corrupt(path, n, "incomplete list property", type);
    if (!scalar_from_name(count_type, property.count_type) || is_float(property.count_type)) {
      return corrupt(path, n, "list count type must be an integer type, not", count_type);
    }
  }
  if (!scalar_from_name(type, property.type)) return corrupt(path, n, "unknown property type", type);
  if (!tokens.next(property.name)) return corrupt(path, n, "property has no name after", type);
  property.role = property.is_list ? Role::none : role_from_name(property.name);
  property.scale = time_scale_to_s(property.name, property.type);
  header.properties[header.property_count++] = property;
  ++header.elements[header.element_count - 1].property_count;
  return {};
}

core::Status read_header(TextScanner& scanner, Header& header, const char* path) noexcept {
  std::string_view line;
  if (!scanner.next_line(line) || line != "ply") {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                       "%s: not a PLY file (first line is not 'ply')", path));
  }
  bool has_format = false;
  while (scanner.next_line(line)) {
    const std::size_t n = scanner.line_number();
    LineTokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword) || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      EDGEPOSE_TRY(read_format(line, n, header, path));
      has_format = true;
    } else if (keyword == "element") {
      EDGEPOSE_TRY(read_element(tokens, n, header, path));
    } else if (keyword == "property") {
      EDGEPOSE_TRY(read_property(tokens, n, header, path));
    } else if (keyword == "end_header") {
      if (!has_format) {
        return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: header has no format line", path));
      }
      return {};
    } else {
      return corrupt(path, n, "is not a PLY header keyword:", keyword);
    }
  }
  return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                     "%s: no end_header line (the header is cut or garbled)", path));
}

core::Status find_vertex(Header& header, const char* path) noexcept {
  std::size_t e = 0;
  while (e < header.element_count && header.elements[e].name != "vertex") ++e;
  if (e == header.element_count) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: no 'vertex' element (%zu elements)",
                                       path, header.element_count));
  }
  header.vertex = e;
  const Element& vertex = header.elements[e];
  for (std::size_t p = vertex.first_property; p < vertex.first_property + vertex.property_count; ++p) {
    Property& property = header.properties[p];
    if (property.role == Role::none) continue;
    bool& seen = header.present[static_cast<std::size_t>(property.role)];
    if (seen) {
      property.role = Role::none;  // the first property of a role wins, as in the PCD parser
    } else {
      seen = true;
    }
  }
  constexpr std::array<const char*, 3> kXyzNames{"x", "y", "z"};
  for (std::size_t k = 0; k < kXyzNames.size(); ++k) {
    if (!header.present[k]) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: vertex element has no '%s' property",
                                         path, kXyzNames[k]));
    }
  }
  return {};
}

tl::unexpected<core::Error> ends_in(const char* path, const Element& element, std::uint64_t record) noexcept {
  return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                     "%s: data ends in element '%.*s' record %llu of %llu", path,
                                     quote_len(element.name), element.name.data(),
                                     static_cast<unsigned long long>(record),
                                     static_cast<unsigned long long>(element.count)));
}

/// Walks the binary records of the elements up to and including the vertex element.
core::Status parse_binary(std::span<const std::byte> data, const Header& header, PointSink& sink,
                          const char* path) noexcept {
  const bool big_endian = header.encoding == Encoding::binary_be;
  std::size_t pos = 0;
  for (std::size_t e = 0; e <= header.vertex; ++e) {
    const Element& element = header.elements[e];
    const bool is_vertex = e == header.vertex;
    const std::span<const Property> properties(header.properties.data() + element.first_property,
                                               element.property_count);
    if (is_vertex) {
      // Fixed-size vertices get the whole size check up front, with the numbers.
      std::size_t record_size = 0;
      bool fixed = true;
      for (const Property& property : properties) {
        fixed = fixed && !property.is_list;
        record_size += scalar_size(property.type);
      }
      const std::size_t left = data.size() - pos;
      if (fixed && record_size > 0 && left / record_size < element.count) {
        return core::fail(core::make_error(core::Errc::truncated, kWhere,
                                           "%s: header says %llu vertices of %zu bytes but only %zu data bytes follow",
                                           path, static_cast<unsigned long long>(element.count), record_size, left));
      }
    }
    for (std::uint64_t record = 0; record < element.count; ++record) {
      RoleValues values{};
      for (const Property& property : properties) {
        if (property.is_list) {
          const std::size_t count_size = scalar_size(property.count_type);
          if (data.size() - pos < count_size) return ends_in(path, element, record);
          const double count = load_scalar(data.data() + pos, property.count_type, big_endian);
          pos += count_size;
          if (count < 0) {
            return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                               "%s: element '%.*s' record %llu has a negative list count", path,
                                               quote_len(element.name), element.name.data(),
                                               static_cast<unsigned long long>(record)));
          }
          const std::size_t items = static_cast<std::size_t>(count);
          if ((data.size() - pos) / scalar_size(property.type) < items) return ends_in(path, element, record);
          pos += items * scalar_size(property.type);
          continue;
        }
        const std::size_t size = scalar_size(property.type);
        if (data.size() - pos < size) return ends_in(path, element, record);
        if (is_vertex && property.role != Role::none) {
          values[static_cast<std::size_t>(property.role)] =
              load_scalar(data.data() + pos, property.type, big_endian) * property.scale;
        }
        pos += size;
      }
      if (is_vertex) sink.add(values);
    }
  }
  return {};
}

/// Reads the ascii token stream of the elements up to and including the vertex element.
core::Status parse_ascii(TextScanner& scanner, const Header& header, PointSink& sink, const char* path) noexcept {
  for (std::size_t e = 0; e <= header.vertex; ++e) {
    const Element& element = header.elements[e];
    const bool is_vertex = e == header.vertex;
    const std::span<const Property> properties(header.properties.data() + element.first_property,
                                               element.property_count);
    for (std::uint64_t record = 0; record < element.count; ++record) {
      RoleValues values{};
      for (const Property& property : properties) {
        std::string_view token;
        if (!scanner.next_token(token)) return ends_in(path, element, record);
        if (property.is_list) {
          std::uint64_t items = 0;
          if (!parse_uint(token, items)) {
            return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                               "%s: line %zu: list count '%.*s' is not a non-negative integer", path,
                                               scanner.line_number(), quote_len(token), token.data()));
          }
          for (std::uint64_t k = 0; k < items; ++k) {
            if (!scanner.next_token(token)) return ends_in(path, element, record);
          }
          continue;
        }
        if (!is_vertex || property.role == Role::none) continue;
        double value = 0.0;
        if (!parse_double(token, value)) {
          return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                             "%s: line %zu: '%.*s' in property '%.*s' is not a number", path,
                                             scanner.line_number(), quote_len(token), token.data(),
                                             quote_len(property.name), property.name.data()));
        }
        values[static_cast<std::size_t>(property.role)] = value * property.scale;
      }
      if (is_vertex) sink.add(values);
    }
  }
  return {};
}

}  // namespace

core::Result<CloudParseResult> parse_ply(std::span<const std::byte> bytes, std::span<core::Point> out,
                                         const char* path) noexcept {
  if (bytes.empty()) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: empty file, no PLY header", path));
  }
  TextScanner scanner(bytes);
  Header header;
  EDGEPOSE_TRY(read_header(scanner, header, path));
  EDGEPOSE_TRY(find_vertex(header, path));

  CloudParseResult result;
  result.points_in_file = static_cast<std::size_t>(header.elements[header.vertex].count);
  result.fields = fields_from_roles(header.present);
  PointSink sink(out, result);
  if (header.encoding == Encoding::ascii) {
    EDGEPOSE_TRY(parse_ascii(scanner, header, sink, path));
  } else {
    EDGEPOSE_TRY(parse_binary(bytes.subspan(scanner.offset()), header, sink, path));
  }
  return result;
}

}  // namespace edgepose::hal::replay::detail
