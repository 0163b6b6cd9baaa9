// SPDX-License-Identifier: Apache-2.0
/// Unit tests of the point-cloud parsers: real PCD/PLY files, generated inputs and bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/hal/replay/point_cloud_file.hpp"

#ifndef EDGEPOSE_SHARED_DATA_DIR
#error "EDGEPOSE_SHARED_DATA_DIR must name the shared/data folder"
#endif

namespace {

using edgepose::core::Errc;
using edgepose::core::Point;
using edgepose::core::Result;
using edgepose::hal::replay::CloudFormat;
using edgepose::hal::replay::CloudParseResult;
using edgepose::hal::replay::parse_point_cloud;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

std::string shared_path(const char* relative) { return std::string(EDGEPOSE_SHARED_DATA_DIR) + "/" + relative; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::span<const std::byte> bytes_of(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

/// Appends a scalar in the requested byte order.
template <typename T>
void put(std::string& out, T value, bool big_endian = false) {
  std::array<char, sizeof(T)> raw;
  std::memcpy(raw.data(), &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw.begin(), raw.end());
  out.append(raw.data(), raw.size());
}

template <typename T>
T get(const std::string& in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  return value;
}

/// The simplest valid LZF stream: literal runs of at most 32 bytes, control byte = length - 1.
std::string lzf_literals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out.push_back(static_cast<char>(n - 1));
    out.append(raw, i, n);
  }
  return out;
}

struct Parsed {
  Result<CloudParseResult> result;
  std::vector<Point> points;
};

Parsed parse(CloudFormat format, const std::string& file, std::size_t capacity = 4096,
             std::size_t scratch_bytes = 1 << 16, const char* path = "mem/scan") {
  Parsed parsed{CloudParseResult{}, std::vector<Point>(capacity)};
  std::vector<std::byte> scratch(scratch_bytes);
  // An exact-size copy: a std::string's terminating NUL would hide a one-byte over-read from
  // the sanitizers.
  const std::span<const std::byte> view = bytes_of(file);
  const std::vector<std::byte> exact(view.begin(), view.end());
  parsed.result = parse_point_cloud(format, exact, parsed.points, scratch, path);
  if (parsed.result) parsed.points.resize(parsed.result->points_stored);
  return parsed;
}

testing::AssertionResult fails_with(const Result<CloudParseResult>& result, Errc code, std::string_view word,
                                    std::string_view path = "mem/scan") {
  if (result) return testing::AssertionFailure() << "parsed " << result->points_stored << " points, expected an error";
  const std::string_view message = result.error().message();
  if (result.error().code != code) {
    return testing::AssertionFailure() << "code " << edgepose::core::to_string(result.error().code) << " (expected "
                                       << edgepose::core::to_string(code) << "): " << message;
  }
  if (!message.starts_with(path)) return testing::AssertionFailure() << "no path prefix: " << message;
  if (message.find(word) == std::string_view::npos) {
    return testing::AssertionFailure() << "no '" << word << "' in: " << message;
  }
  return testing::AssertionSuccess();
}

// ---------------------------------------------------------------- PCD writer for the tests

struct PcdField {
  std::string name;
  char type;
  int size;
  int count;
};

enum class PcdData { ascii, binary, binary_compressed };

void put_pcd_value(std::string& out, const PcdField& f, double v) {
  if (f.type == 'F' && f.size == 4) return put(out, static_cast<float>(v));
  if (f.type == 'F' && f.size == 8) return put(out, v);
  if (f.type == 'I' && f.size == 1) return put(out, static_cast<std::int8_t>(v));
  if (f.type == 'I' && f.size == 2) return put(out, static_cast<std::int16_t>(v));
  if (f.type == 'I' && f.size == 4) return put(out, static_cast<std::int32_t>(v));
  if (f.type == 'U' && f.size == 1) return put(out, static_cast<std::uint8_t>(v));
  if (f.type == 'U' && f.size == 2) return put(out, static_cast<std::uint16_t>(v));
  if (f.type == 'U' && f.size == 4) return put(out, static_cast<std::uint32_t>(v));
  ADD_FAILURE() << "test writer lacks type " << f.type << f.size;
}

std::string pcd_header(const std::vector<PcdField>& fields, std::size_t width, std::size_t height,
                       const char* data) {
  // Appends piece by piece: GCC 12 warns falsely (-Wrestrict) on chained string operator+.
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h.append(" ").append(f.name);
  h += "\nSIZE";
  for (const auto& f : fields) h.append(" ").append(std::to_string(f.size));
  h += "\nTYPE";
  for (const auto& f : fields) h.append(" ").push_back(f.type);
  h += "\nCOUNT";
  for (const auto& f : fields) h.append(" ").append(std::to_string(f.count));
  h.append("\nWIDTH ").append(std::to_string(width)).append("\nHEIGHT ").append(std::to_string(height));
  h.append("\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS ").append(std::to_string(width * height));
  h.append("\nDATA ").append(data).append("\n");
  return h;
}

/// `rows` hold each point's values, every field's COUNT values in field order.
std::string make_pcd(const std::vector<PcdField>& fields, const std::vector<std::vector<double>>& rows,
                     PcdData data, std::size_t height = 1) {
  const std::size_t width = rows.size() / height;
  if (data == PcdData::ascii) {
    std::string out = pcd_header(fields, width, height, "ascii");
    for (const auto& row : rows) {
      for (std::size_t k = 0; k < row.size(); ++k) {
        char buf[40];
        std::snprintf(buf, sizeof buf, k == 0 ? "%.17g" : " %.17g", row[k]);
        out += buf;
      }
      out += "\n";
    }
    return out;
  }
  std::string body;
  if (data == PcdData::binary) {
    for (const auto& row : rows) {
      std::size_t k = 0;
      for (const auto& f : fields) {
        for (int c = 0; c < f.count; ++c) put_pcd_value(body, f, row[k++]);
      }
    }
    return pcd_header(fields, width, height, "binary") + body;
  }
  std::size_t first = 0;  // index of the field's first value in a row
  for (const auto& f : fields) {
    for (const auto& row : rows) {
      for (int c = 0; c < f.count; ++c) put_pcd_value(body, f, row[first + static_cast<std::size_t>(c)]);
    }
    first += static_cast<std::size_t>(f.count);
  }
  const std::string lzf = lzf_literals(body);
  std::string out = pcd_header(fields, width, height, "binary_compressed");
  put(out, static_cast<std::uint32_t>(lzf.size()));
  put(out, static_cast<std::uint32_t>(body.size()));
  return out + lzf;
}

const std::vector<PcdField> kXyzi{{"x", 'F', 4, 1}, {"y", 'F', 4, 1}, {"z", 'F', 4, 1}, {"intensity", 'F', 4, 1}};

std::vector<std::vector<double>> sample_rows(std::size_t n) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = static_cast<double>(i);
    rows.push_back({0.5 + v, -1.25 * v, 2.0 + 0.125 * v, 10.0 + v});
  }
  return rows;
}

// ---------------------------------------------------------------- format names

TEST(CloudFormatNames, FromPathIsCaseInsensitiveAndNeedsAnExtension) {
  using edgepose::hal::replay::cloud_format_from_path;
  EXPECT_EQ(cloud_format_from_path("a/b/scan.PCD"), CloudFormat::pcd);
  EXPECT_EQ(cloud_format_from_path("000001.bin"), CloudFormat::kitti_bin);
  EXPECT_EQ(cloud_format_from_path("mesh.Ply"), CloudFormat::ply);
  EXPECT_EQ(cloud_format_from_path("scan.las"), std::nullopt);
  EXPECT_EQ(cloud_format_from_path("no_extension"), std::nullopt);
  EXPECT_EQ(cloud_format_from_path("dir.pcd/scan"), std::nullopt);
}

TEST(CloudFormatNames, ParseAndToStringRoundTrip) {
  using edgepose::hal::replay::parse_cloud_format;
  for (const CloudFormat f : {CloudFormat::kitti_bin, CloudFormat::pcd, CloudFormat::ply}) {
    EXPECT_EQ(parse_cloud_format(edgepose::hal::replay::to_string(f)), f);
  }
  EXPECT_EQ(parse_cloud_format("las"), std::nullopt);
}

// ---------------------------------------------------------------- PCD, real files

TEST(PcdReal, BunnyAsciiFirstPointAndCount) {
  const std::string file = read_all(shared_path("bunny/bun0.pcd"));
  ASSERT_FALSE(file.empty());
  const Parsed p = parse(CloudFormat::pcd, file, 1000, 0);
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 397U);
  EXPECT_EQ(p.result->points_stored, 397U);
  EXPECT_EQ(p.result->points_invalid, 0U);
  EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz);  // normals and curvature are skipped
  // First data row of the file: 0.0054215998 0.11349 0.040748999 -0.16884723 ...
  EXPECT_FLOAT_EQ(p.points[0].x_m, 0.0054215998f);
  EXPECT_FLOAT_EQ(p.points[0].y_m, 0.11349f);
  EXPECT_FLOAT_EQ(p.points[0].z_m, 0.040748999f);
  EXPECT_EQ(p.points[0].intensity, 0.0f);
}

TEST(PcdReal, OutdoorBinaryMatchesRawFloats) {
  const std::string path = shared_path("lidar_pair_outdoor/251370668.pcd");
  const std::string file = read_all(path);
  ASSERT_FALSE(file.empty());
  const Parsed p = parse(CloudFormat::pcd, file, 100000, 0, path.c_str());
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 69088U);
  EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz | edgepose::core::kFieldIntensity);

  // Independent reading: 16-byte records of float x y z intensity right after "DATA binary\n".
  const std::string marker = "DATA binary\n";
  const std::size_t offset = file.find(marker) + marker.size();
  ASSERT_EQ(file.size() - offset, 69088U * 16U);
  std::array<float, 3> lo{INFINITY, INFINITY, INFINITY};
  std::array<float, 3> hi{-INFINITY, -INFINITY, -INFINITY};
  std::size_t finite = 0;
  for (std::size_t i = 0; i < 69088; ++i) {
    std::array<float, 3> xyz{};
    for (std::size_t k = 0; k < 3; ++k) xyz[k] = get<float>(file, offset + 16 * i + 4 * k);
    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[k]);
      hi[k] = std::max(hi[k], xyz[k]);
    }
    ++finite;
  }
  EXPECT_EQ(p.result->points_stored, finite);
  EXPECT_EQ(p.result->points_invalid, 69088U - finite);
  std::array<float, 3> plo{INFINITY, INFINITY, INFINITY};
  std::array<float, 3> phi{-INFINITY, -INFINITY, -INFINITY};
  for (const Point& q : p.points) {
    const std::array<float, 3> xyz{q.x_m, q.y_m, q.z_m};
    for (std::size_t k = 0; k < 3; ++k) {
      plo[k] = std::min(plo[k], xyz[k]);
      phi[k] = std::max(phi[k], xyz[k]);
    }
  }
  EXPECT_EQ(plo, lo);
  EXPECT_EQ(phi, hi);
  EXPECT_GT(hi[0] - lo[0], 10.0f);  // an outdoor scan spans tens of metres
  EXPECT_EQ(p.points[0].intensity, get<float>(file, offset + 12));
}

TEST(PcdReal, OutdoorBinaryTruncatedNamesTheNumbers) {
  const std::string path = shared_path("lidar_pair_outdoor/251370668.pcd");
  std::string file = read_all(path);
  file.resize(file.size() - 5);
  const Parsed p = parse(CloudFormat::pcd, file, 100000, 0, "scan.pcd");
  ASSERT_TRUE(fails_with(p.result, Errc::truncated, "69088 points of 16 bytes", "scan.pcd"));
  EXPECT_NE(p.result.error().message().find(std::to_string(69088 * 16 - 5)), std::string_view::npos);
}

// ---------------------------------------------------------------- PCD, generated

TEST(PcdGenerated, AllDataKindsAgreeOnMixedLayout) {
  // Fields of every width, COUNT > 1 fields to skip, and Ouster-style "t" in nanoseconds.
  const std::vector<PcdField> fields{{"x", 'F', 4, 1},        {"normal", 'F', 4, 3}, {"y", 'F', 4, 1},
                                     {"z", 'F', 8, 1},        {"rgba", 'U', 1, 4},   {"intensity", 'U', 2, 1},
                                     {"t", 'U', 4, 1},        {"ring", 'U', 2, 1},   {"pad", 'I', 1, 2}};
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < 40; ++i) {
    const double v = i;
    rows.push_back({1.5 * v, 9, 9, 9, -v, 0.25 * v + 100, 1, 2, 3, 4, 300 + v, 1000000 * v, v / 4 * 4, -1, -2});
  }
  for (const PcdData kind : {PcdData::ascii, PcdData::binary, PcdData::binary_compressed}) {
    SCOPED_TRACE(static_cast<int>(kind));
    const Parsed p = parse(CloudFormat::pcd, make_pcd(fields, rows, kind));
    ASSERT_TRUE(p.result) << p.result.error().message();
    EXPECT_EQ(p.result->points_in_file, 40U);
    ASSERT_EQ(p.result->points_stored, 40U);
    EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz | edgepose::core::kFieldIntensity |
                                    edgepose::core::kFieldTime | edgepose::core::kFieldRing);
    for (std::size_t i = 0; i < 40; ++i) {
      const double v = static_cast<double>(i);
      EXPECT_EQ(p.points[i].x_m, static_cast<float>(1.5 * v));
      EXPECT_EQ(p.points[i].y_m, static_cast<float>(-v));
      EXPECT_EQ(p.points[i].z_m, static_cast<float>(0.25 * v + 100));
      EXPECT_EQ(p.points[i].intensity, static_cast<float>(300 + v));
      EXPECT_FLOAT_EQ(p.points[i].t_rel_s, static_cast<float>(1e-3 * v));
      EXPECT_EQ(p.points[i].ring, i);
    }
  }
}

TEST(PcdGenerated, FloatTimeIsSeconds) {
  const std::vector<PcdField> fields{{"x", 'F', 4, 1}, {"y", 'F', 4, 1}, {"z", 'F', 4, 1}, {"time", 'F', 4, 1}};
  const Parsed p = parse(CloudFormat::pcd, make_pcd(fields, {{1, 2, 3, 0.05}}, PcdData::binary));
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_FLOAT_EQ(p.points[0].t_rel_s, 0.05f);
}

TEST(PcdGenerated, OrganisedCloudSkipsNanPoints) {
  auto rows = sample_rows(6);
  rows[1][0] = kNan;
  rows[4][2] = kNan;
  for (const PcdData kind : {PcdData::ascii, PcdData::binary, PcdData::binary_compressed}) {
    SCOPED_TRACE(static_cast<int>(kind));
    const Parsed p = parse(CloudFormat::pcd, make_pcd(kXyzi, rows, kind, 2));
    ASSERT_TRUE(p.result) << p.result.error().message();
    EXPECT_EQ(p.result->points_in_file, 6U);
    EXPECT_EQ(p.result->points_stored, 4U);
    EXPECT_EQ(p.result->points_invalid, 2U);
    ASSERT_EQ(p.points.size(), 4U);
    EXPECT_EQ(p.points[1].x_m, 2.5f);  // row 2: rows 1 is skipped, the order is kept
    EXPECT_EQ(p.points[3].intensity, 15.0f);
  }
}

TEST(PcdGenerated, InfiniteAndOutOfFloatRangeCoordinatesAreInvalid) {
  const std::vector<PcdField> fields{{"x", 'F', 8, 1}, {"y", 'F', 8, 1}, {"z", 'F', 8, 1}, {"intensity", 'F', 8, 1}};
  const Parsed p = parse(CloudFormat::pcd, make_pcd(fields, {{1e300, 0, 0, 0}, {0, -INFINITY, 0, 0}, {1, 2, 3, 1e300}},
                                                    PcdData::binary));
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_invalid, 2U);
  ASSERT_EQ(p.points.size(), 1U);
  EXPECT_EQ(p.points[0].intensity, std::numeric_limits<float>::max());  // clamped, not undefined
}

TEST(PcdGenerated, OverflowStoresWhatFitsAndCountsTheRest) {
  for (const PcdData kind : {PcdData::ascii, PcdData::binary, PcdData::binary_compressed}) {
    const Parsed p = parse(CloudFormat::pcd, make_pcd(kXyzi, sample_rows(5), kind), 2);
    ASSERT_TRUE(p.result) << p.result.error().message();
    EXPECT_EQ(p.result->points_stored, 2U);
    EXPECT_EQ(p.result->points_dropped, 3U);
    EXPECT_EQ(p.points[1].x_m, 1.5f);
  }
}

TEST(PcdGenerated, ZeroPointsIsAnEmptyCloud) {
  const Parsed p = parse(CloudFormat::pcd, pcd_header(kXyzi, 0, 1, "binary"));
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 0U);
  EXPECT_EQ(p.result->points_stored, 0U);
}

TEST(PcdGenerated, HeaderToleratesCrlfBlankAndCommentLines) {
  std::string file = "# comment\r\n\r\nVERSION .7\r\nFIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\n"
                     "WIDTH 2\r\n# between\r\nHEIGHT 1\r\nPOINTS 2\r\nDATA ascii\r\n1 2 3\r\n\r\n+4 5e0 -6\r\n";
  const Parsed p = parse(CloudFormat::pcd, file);
  ASSERT_TRUE(p.result) << p.result.error().message();
  ASSERT_EQ(p.points.size(), 2U);
  EXPECT_EQ(p.points[1].x_m, 4.0f);
  EXPECT_EQ(p.points[1].z_m, -6.0f);
}

/// binary_compressed file for x y z (F4) with a hand-written LZF stream.
std::string compressed_xyz(std::size_t points, const std::string& lzf, std::size_t uncompressed) {
  std::string out = pcd_header({{"x", 'F', 4, 1}, {"y", 'F', 4, 1}, {"z", 'F', 4, 1}}, points, 1, "binary_compressed");
  put(out, static_cast<std::uint32_t>(lzf.size()));
  put(out, static_cast<std::uint32_t>(uncompressed));
  return out + lzf;
}

/// One column of `points` copies of `value`: a 4-byte literal, then one back reference
/// (distance 4) that repeats it, in the short (length <= 8) or long (extra byte) form.
std::string repeated_column(float value, std::size_t points) {
  std::string lzf(1, '\x03');
  put(lzf, value);
  const std::size_t length = 4 * (points - 1);
  const std::size_t field = length - 2;
  if (field < 7) {
    lzf.push_back(static_cast<char>(field << 5));
  } else {
    lzf.push_back(static_cast<char>(7 << 5));
    lzf.push_back(static_cast<char>(field - 7));
  }
  lzf.push_back('\x03');  // distance - 1, low byte
  return lzf;
}

TEST(PcdCompressed, BackReferencesShortAndLong) {
  for (const std::size_t points : {std::size_t{3}, std::size_t{10}, std::size_t{60}}) {
    SCOPED_TRACE(points);
    const std::string lzf =
        repeated_column(1.0f, points) + repeated_column(-2.0f, points) + repeated_column(3.5f, points);
    const Parsed p = parse(CloudFormat::pcd, compressed_xyz(points, lzf, points * 12));
    ASSERT_TRUE(p.result) << p.result.error().message();
    ASSERT_EQ(p.points.size(), points);
    for (const Point& q : p.points) {
      EXPECT_EQ(q.x_m, 1.0f);
      EXPECT_EQ(q.y_m, -2.0f);
      EXPECT_EQ(q.z_m, 3.5f);
    }
  }
}

TEST(PcdCompressed, OverlappingReferenceRepeatsOneByte) {
  // 12 bytes of 0x00 (x = y = z = 0) from one literal byte and a distance-1 reference of 11.
  const std::string lzf{'\x00', '\x00', static_cast<char>(7 << 5), '\x02', '\x00'};
  const Parsed p = parse(CloudFormat::pcd, compressed_xyz(1, lzf, 12));
  ASSERT_TRUE(p.result) << p.result.error().message();
  ASSERT_EQ(p.points.size(), 1U);
  EXPECT_EQ(p.points[0].x_m, 0.0f);
}

TEST(PcdCompressed, BadStreams) {
  const std::string good = make_pcd(kXyzi, sample_rows(4), PcdData::binary_compressed);
  const std::size_t data = good.find("binary_compressed\n") + 18;

  // A reference before the start of the output.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(1, std::string{'\x20', '\x05'}, 12)).result,
                         Errc::corrupt_data, "back reference"));
  // A literal run longer than the block.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(1, std::string{'\x0b', '\x00'}, 12)).result,
                         Errc::corrupt_data, "LZF"));
  // A reference cut after its control byte.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(1, std::string{'\x00', '\x00', '\x20'}, 12)).result,
                         Errc::corrupt_data, "LZF"));
  // Expands to fewer bytes than the header promises.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(1, lzf_literals(std::string(8, '\0')), 12)).result,
                         Errc::corrupt_data, "expands to 8"));
  // Expands to more.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(1, lzf_literals(std::string(16, '\0')), 12)).result,
                         Errc::corrupt_data, "LZF"));
  // Uncompressed size that disagrees with POINTS x record size.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, compressed_xyz(2, lzf_literals(std::string(12, '\0')), 12)).result,
                         Errc::corrupt_data, "uncompressed size 12"));
  // Size words cut.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, good.substr(0, data + 6)).result, Errc::truncated, "size header"));
  // Block shorter than its size word.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, good.substr(0, good.size() - 1)).result, Errc::truncated,
                         "compressed block"));
  // Scratch too small for the decompressed columns.
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, good, 16, 63).result, Errc::overflow, "needs 64"));
}

// ---------------------------------------------------------------- PCD, bad input

std::string replace_line(std::string file, const std::string& from, const std::string& to) {
  const std::size_t at = file.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return file.replace(at, from.size(), to);
}

TEST(PcdBad, HeaderErrors) {
  const std::string good = make_pcd(kXyzi, sample_rows(3), PcdData::ascii);
  ASSERT_TRUE(parse(CloudFormat::pcd, good).result);
  struct Case {
    std::string from, to;
    Errc code;
    const char* word;
  };
  const std::vector<Case> cases{
      {"DATA ascii", "DATA xml", Errc::unsupported, "'xml'"},
      {"DATA ascii", "DATA", Errc::corrupt_data, "DATA"},
      {"POINTS 3", "POINTS 4", Errc::corrupt_data, "POINTS 4 but WIDTH x HEIGHT = 3 x 1 = 3"},
      {"SIZE 4 4 4 4", "SIZE 4 4 4", Errc::corrupt_data, "SIZE has 3 values but FIELDS names 4"},
      {"TYPE F F F F", "TYPE F F F F F", Errc::corrupt_data, "TYPE has 5 values"},
      {"COUNT 1 1 1 1", "COUNT 1 1", Errc::corrupt_data, "COUNT has 2 values"},
      {"COUNT 1 1 1 1", "COUNT 1 1 0 1", Errc::corrupt_data, "COUNT 0"},
      {"TYPE F F F F", "TYPE F F X F", Errc::corrupt_data, "TYPE X SIZE 4"},
      {"SIZE 4 4 4 4", "SIZE 4 4 4 3", Errc::corrupt_data, "'intensity' has TYPE F SIZE 3"},
      {"TYPE F F F F", "TYPE F I F F", Errc::corrupt_data, "'y' must be TYPE F"},
      {"TYPE F F F F", "TYPE FF F F F", Errc::corrupt_data, "TYPE must be F, I or U"},
      {"FIELDS x y z intensity", "FIELDS x y w intensity", Errc::corrupt_data, "no 'z'"},
      {"FIELDS x y z intensity\n", "", Errc::corrupt_data, "no FIELDS"},
      {"WIDTH 3\n", "", Errc::corrupt_data, "no WIDTH"},
      {"WIDTH 3", "WIDTH three", Errc::corrupt_data, "WIDTH"},
      {"WIDTH 3", "WIDTH 3 4", Errc::corrupt_data, "extra value"},
      {"SIZE 4 4 4 4", "SIZE 4 4 four 4", Errc::corrupt_data, "'four'"},
      {"VERSION 0.7", "VERSON 0.7", Errc::corrupt_data, "'VERSON'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, replace_line(good, c.from, c.to)).result, c.code, c.word));
  }
  const std::string no_data = replace_line(pcd_header(kXyzi, 3, 1, "ascii"), "DATA ascii\n", "");
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, no_data).result, Errc::corrupt_data, "no DATA line"));
}

TEST(PcdBad, EmptyFileAndOtherFormats) {
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, "").result, Errc::corrupt_data, "empty"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, "ply\nformat ascii 1.0\n").result, Errc::corrupt_data, "'ply'"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, std::string(64, '\x7f')).result, Errc::corrupt_data, "header line 1"));
}

TEST(PcdBad, AsciiRows) {
  const std::string head = pcd_header(kXyzi, 2, 1, "ascii");
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, head + "1 2 3 4\n1 2 abc 4\n").result, Errc::corrupt_data,
                         "line 13: 'abc' in field 'z' is not a number"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, head + "1 2 3 4\n1 2 3\n").result, Errc::corrupt_data,
                         "line 13 has 3 values, header says 4"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, head + "1 2 3 4 5\n1 2 3 4\n").result, Errc::corrupt_data,
                         "more than the 4 values"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, head + "1 2 3 4\n").result, Errc::truncated,
                         "ends after 1 rows"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::pcd, head + "1 2 3 4\n1 2 3 4x\n").result, Errc::corrupt_data, "'4x'"));
}

TEST(PcdBad, EveryCutOfABinaryFileFailsCleanly) {
  for (const PcdData kind : {PcdData::binary, PcdData::binary_compressed, PcdData::ascii}) {
    const std::string good = make_pcd(kXyzi, sample_rows(5), kind);
    const std::size_t header_end = good.find("DATA") + 5;
    for (std::size_t n = header_end; n < good.size(); ++n) {
      const Parsed p = parse(CloudFormat::pcd, good.substr(0, n));
      // A cut ascii file may still end on a whole number; only a row count short is certain.
      if (kind == PcdData::ascii && p.result) continue;
      ASSERT_FALSE(p.result) << "cut at " << n;
      const Errc code = p.result.error().code;
      EXPECT_TRUE(code == Errc::truncated || code == Errc::corrupt_data || code == Errc::unsupported)
          << p.result.error().message();
    }
  }
}

// ---------------------------------------------------------------- PLY

TEST(PlyReal, KnotVerticesMatchRawFloats) {
  const std::string file = read_all(shared_path("rgbd_redwood/knot.ply"));
  ASSERT_FALSE(file.empty());
  const Parsed p = parse(CloudFormat::ply, file, 2000);
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 1440U);
  ASSERT_EQ(p.result->points_stored, 1440U);
  EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz);
  const std::size_t offset = file.find("end_header\n") + 11;
  for (std::size_t i : {std::size_t{0}, std::size_t{719}, std::size_t{1439}}) {
    EXPECT_EQ(p.points[i].x_m, get<float>(file, offset + 12 * i));
    EXPECT_EQ(p.points[i].y_m, get<float>(file, offset + 12 * i + 4));
    EXPECT_EQ(p.points[i].z_m, get<float>(file, offset + 12 * i + 8));
  }
}

TEST(PlyReal, KnotWithFacesFirstWalksTheLists) {
  // The same mesh with its face element moved before the vertices, so the parser has to walk
  // 2880 variable-length lists to find them.
  const std::string file = read_all(shared_path("rgbd_redwood/knot.ply"));
  const std::size_t offset = file.find("end_header\n") + 11;
  const std::string vertices = file.substr(offset, 1440 * 12);
  const std::string faces = file.substr(offset + 1440 * 12);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment faces first\nelement face 2880\n"
      "property list uchar int vertex_indices\nelement vertex 1440\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  const Parsed reordered = parse(CloudFormat::ply, header + faces + vertices, 2000);
  const Parsed original = parse(CloudFormat::ply, file, 2000);
  ASSERT_TRUE(reordered.result) << reordered.result.error().message();
  ASSERT_EQ(reordered.points.size(), 1440U);
  for (std::size_t i = 0; i < 1440; ++i) {
    ASSERT_EQ(reordered.points[i].x_m, original.points[i].x_m);
    ASSERT_EQ(reordered.points[i].z_m, original.points[i].z_m);
  }
  // Cut inside the faces: the error names the element.
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, header + faces.substr(0, 1000)).result, Errc::truncated,
                         "element 'face' record 76 of 2880"));
}

const char* kAsciiPly =
    "ply\r\n"
    "format ascii 1.0\r\n"
    "comment written by hand\r\n"
    "obj_info scanner none\r\n"
    "element camera 1\r\n"
    "property float32 focal\r\n"
    "element face 2\r\n"
    "property list uint8 int32 vertex_indices\r\n"
    "element vertex 3\r\n"
    "property float x\r\n"
    "property float y\r\n"
    "property float z\r\n"
    "property uchar scalar_intensity\r\n"
    "property ushort ring\r\n"
    "property float time\r\n"
    "property list uchar float extras\r\n"
    "end_header\r\n"
    "525\r\n"
    "3 0 1 2\r\n"
    "4 0 1 2 0\r\n"
    "1 2 3 10 4 0.5 0\r\n"
    "-1 -2 -3e1 20 5 0.25 2 7 8\r\n"
    "nan 0 0 30 6 0.125 1 9\r\n";

TEST(PlyGenerated, AsciiWithElementsBeforeVertex) {
  const Parsed p = parse(CloudFormat::ply, kAsciiPly);
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 3U);
  EXPECT_EQ(p.result->points_stored, 2U);
  EXPECT_EQ(p.result->points_invalid, 1U);
  EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz | edgepose::core::kFieldIntensity |
                                  edgepose::core::kFieldTime | edgepose::core::kFieldRing);
  ASSERT_EQ(p.points.size(), 2U);
  EXPECT_EQ(p.points[1].x_m, -1.0f);
  EXPECT_EQ(p.points[1].z_m, -30.0f);
  EXPECT_EQ(p.points[1].intensity, 20.0f);
  EXPECT_EQ(p.points[1].ring, 5);
  EXPECT_EQ(p.points[1].t_rel_s, 0.25f);
}

TEST(PlyGenerated, AsciiErrors) {
  const std::string good = kAsciiPly;
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, replace_line(good, "-3e1", "minus")).result, Errc::corrupt_data,
                         "line 22: 'minus' in property 'z' is not a number"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, good.substr(0, good.size() - 6)).result, Errc::truncated,
                         "element 'vertex' record 2 of 3"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, replace_line(good, "4 0 1 2 0", "x 0 1 2 0")).result,
                         Errc::corrupt_data, "list count 'x'"));
}

/// A binary PLY with a face element (lists) after the vertices, as knot.ply has.
std::string binary_ply(bool big_endian, std::size_t vertices) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(vertices) +
                    "\nproperty double x\nproperty double y\nproperty double z\nproperty uint8 intensity\n"
                    "property int16 other\nproperty uint t\nelement face 1\nproperty list uchar uint vertex_index\n"
                    "end_header\n";
  for (std::size_t i = 0; i < vertices; ++i) {
    const double v = static_cast<double>(i);
    put(out, 0.1 * v, big_endian);
    put(out, -7.0 - v, big_endian);
    put(out, 1e3 + v, big_endian);
    put(out, static_cast<std::uint8_t>(200 + i), big_endian);
    put(out, static_cast<std::int16_t>(-300), big_endian);
    put(out, static_cast<std::uint32_t>(5000000 * i), big_endian);
  }
  put(out, static_cast<std::uint8_t>(3), big_endian);
  for (std::uint32_t k = 0; k < 3; ++k) put(out, k, big_endian);
  return out;
}

TEST(PlyGenerated, BinaryBothByteOrdersAgree) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big);
    const Parsed p = parse(CloudFormat::ply, binary_ply(big, 4));
    ASSERT_TRUE(p.result) << p.result.error().message();
    ASSERT_EQ(p.points.size(), 4U);
    EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz | edgepose::core::kFieldIntensity |
                                    edgepose::core::kFieldTime);
    for (std::size_t i = 0; i < 4; ++i) {
      const double v = static_cast<double>(i);
      EXPECT_EQ(p.points[i].x_m, static_cast<float>(0.1 * v));
      EXPECT_EQ(p.points[i].y_m, static_cast<float>(-7.0 - v));
      EXPECT_EQ(p.points[i].z_m, static_cast<float>(1e3 + v));
      EXPECT_EQ(p.points[i].intensity, static_cast<float>(200 + i));
      EXPECT_FLOAT_EQ(p.points[i].t_rel_s, static_cast<float>(5e-3 * v));  // unsigned "t" is ns
    }
  }
}

TEST(PlyGenerated, OverflowCounts) {
  const Parsed p = parse(CloudFormat::ply, binary_ply(false, 9), 4);
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_stored, 4U);
  EXPECT_EQ(p.result->points_dropped, 5U);
}

TEST(PlyGenerated, TruncatedVerticesNameTheNumbers) {
  const std::string good = binary_ply(false, 4);
  const std::size_t offset = good.find("end_header\n") + 11;
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, good.substr(0, offset + 100)).result, Errc::truncated,
                         "4 vertices of 31 bytes but only 100 data bytes follow"));
  for (std::size_t n = offset; n < offset + 4 * 31; ++n) {
    ASSERT_FALSE(parse(CloudFormat::ply, good.substr(0, n)).result) << n;
  }
  // The face element after the vertices is never read, so a cut there does not matter.
  EXPECT_TRUE(parse(CloudFormat::ply, good.substr(0, offset + 4 * 31)).result);
}

TEST(PlyBad, HeaderErrors) {
  const std::string good = kAsciiPly;
  struct Case {
    std::string from, to;
    Errc code;
    const char* word;
  };
  const std::vector<Case> cases{
      {"ply\r\n", "plx\r\n", Errc::corrupt_data, "not a PLY file"},
      {"format ascii 1.0\r\n", "", Errc::corrupt_data, "no format"},
      {"format ascii 1.0", "format ebcdic 1.0", Errc::corrupt_data, "'ebcdic'"},
      {"format ascii 1.0", "format ascii 2.0", Errc::unsupported, "'2.0'"},
      {"format ascii 1.0", "format ascii", Errc::corrupt_data, "format"},
      {"property float y", "property half y", Errc::corrupt_data, "unknown property type 'half'"},
      {"property float z", "property float w", Errc::corrupt_data, "no 'z' property"},
      {"element vertex 3", "element vertices 3", Errc::corrupt_data, "no 'vertex' element"},
      {"element vertex 3", "element vertex three", Errc::corrupt_data, "element <name> <count>"},
      {"property list uint8 int32", "property list float int32", Errc::corrupt_data, "list count type"},
      {"property list uint8 int32 vertex_indices", "property list uint8", Errc::corrupt_data, "incomplete list"},
      {"obj_info", "bogus", Errc::corrupt_data, "'bogus'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    EXPECT_TRUE(fails_with(parse(CloudFormat::ply, replace_line(good, c.from, c.to)).result, c.code, c.word));
  }
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, "ply\nformat ascii 1.0\nproperty float x\nend_header\n").result,
                         Errc::corrupt_data, "property before any element"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n").result,
                         Errc::corrupt_data, "no end_header"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::ply, "").result, Errc::corrupt_data, "empty"));
}

// ---------------------------------------------------------------- KITTI

std::string kitti(const std::vector<std::array<float, 4>>& points) {
  std::string out;
  for (const auto& p : points) {
    for (const float v : p) put(out, v);
  }
  return out;
}

TEST(Kitti, ReadsPointsAndSkipsNan) {
  const Parsed p = parse(CloudFormat::kitti_bin, kitti({{1, 2, 3, 0.5f}, {kNan, 0, 0, 1}, {-4, -5, -6, 0.25f}}));
  ASSERT_TRUE(p.result) << p.result.error().message();
  EXPECT_EQ(p.result->points_in_file, 3U);
  EXPECT_EQ(p.result->points_invalid, 1U);
  EXPECT_EQ(p.result->fields, edgepose::core::kFieldXyz | edgepose::core::kFieldIntensity);
  ASSERT_EQ(p.points.size(), 2U);
  EXPECT_EQ(p.points[1].x_m, -4.0f);
  EXPECT_EQ(p.points[1].z_m, -6.0f);
  EXPECT_EQ(p.points[1].intensity, 0.25f);
}

TEST(Kitti, OverflowAndErrors) {
  const Parsed full = parse(CloudFormat::kitti_bin, kitti({{1, 2, 3, 0}, {4, 5, 6, 0}, {7, 8, 9, 0}}), 1);
  ASSERT_TRUE(full.result);
  EXPECT_EQ(full.result->points_stored, 1U);
  EXPECT_EQ(full.result->points_dropped, 2U);
  std::string odd = kitti({{1, 2, 3, 0}});
  odd.push_back('\0');
  EXPECT_TRUE(fails_with(parse(CloudFormat::kitti_bin, odd, 16, 0, "000001.bin").result, Errc::truncated,
                         "size 17 bytes is not a multiple of 16", "000001.bin"));
  EXPECT_TRUE(fails_with(parse(CloudFormat::kitti_bin, "").result, Errc::corrupt_data, "no points"));
}

TEST(Dispatch, NullPathStillGivesAPrefix) {
  std::vector<Point> out(4);
  const auto r = parse_point_cloud(CloudFormat::kitti_bin, {}, out, {}, nullptr);
  ASSERT_FALSE(r);
  EXPECT_TRUE(r.error().message().starts_with("<memory>"));
}

}  // namespace
