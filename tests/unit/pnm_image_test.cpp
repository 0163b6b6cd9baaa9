// SPDX-License-Identifier: Apache-2.0
/// Unit tests of the PNM (P5/P6) header parser and decoder, on images built in memory.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/hal/replay/pnm_image.hpp"

namespace {

using edgepose::core::Errc;
using edgepose::core::PixelFormat;
using edgepose::hal::replay::decode_pnm;
using edgepose::hal::replay::parse_pnm_header;
using edgepose::hal::replay::PnmInfo;

std::span<const std::byte> bytes_of(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

testing::AssertionResult fails_with(const edgepose::core::Result<PnmInfo>& result, Errc code, std::string_view word) {
  if (result) return testing::AssertionFailure() << "decoded, expected an error";
  const std::string_view message = result.error().message();
  if (result.error().code != code) {
    return testing::AssertionFailure() << "code " << edgepose::core::to_string(result.error().code) << ": " << message;
  }
  if (!message.starts_with("img.pgm")) return testing::AssertionFailure() << "no path prefix: " << message;
  if (message.find(word) == std::string_view::npos) {
    return testing::AssertionFailure() << "no '" << word << "' in " << message;
  }
  return testing::AssertionSuccess();
}

edgepose::core::Result<PnmInfo> decode(const std::string& file, std::vector<std::byte>& out) {
  // An exact-size copy, so that the sanitizers see any read past the end.
  const std::span<const std::byte> view = bytes_of(file);
  const std::vector<std::byte> exact(view.begin(), view.end());
  return decode_pnm(exact, out, "img.pgm");
}

TEST(Pnm, GreyEightBitWithComments) {
  const std::string file = std::string("P5\n# made by hand\n3 # width\n2\n255\n") + "\x01\x02\x03\x04\x05\xff";
  std::vector<std::byte> out(6);
  const auto info = decode(file, out);
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->width, 3U);
  EXPECT_EQ(info->height, 2U);
  EXPECT_EQ(info->format, PixelFormat::mono8);
  EXPECT_EQ(info->stride_bytes, 3U);
  EXPECT_EQ(out[0], std::byte{1});
  EXPECT_EQ(out[5], std::byte{0xff});
}

TEST(Pnm, HeaderOnlyNeedsNoPixels) {
  const auto info = parse_pnm_header(bytes_of("P6 640 480 255\n"), "img.pgm");
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->format, PixelFormat::rgb8);
  EXPECT_EQ(info->stride_bytes, 1920U);
  EXPECT_EQ(info->height, 480U);
}

TEST(Pnm, GreySixteenBitIsBigEndianInTheFile) {
  const std::string file = std::string("P5 2 1 4095\n") + std::string("\x01\x02\x0f\xfe", 4);
  std::vector<std::byte> out(4);
  const auto info = decode(file, out);
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->format, PixelFormat::mono16);
  EXPECT_EQ(info->stride_bytes, 4U);
  std::uint16_t samples[2];
  std::memcpy(samples, out.data(), sizeof samples);
  EXPECT_EQ(samples[0], 0x0102);
  EXPECT_EQ(samples[1], 0x0ffe);
}

TEST(Pnm, RgbEightBit) {
  const std::string file = std::string("P6\n1 2\n255\t") + "\x0a\x0b\x0c\x0d\x0e\x0f";
  std::vector<std::byte> out(6);
  const auto info = decode(file, out);
  ASSERT_TRUE(info) << info.error().message();
  EXPECT_EQ(info->format, PixelFormat::rgb8);
  EXPECT_EQ(out[3], std::byte{0x0d});
}

TEST(Pnm, BadHeaders) {
  std::vector<std::byte> out(64);
  EXPECT_TRUE(fails_with(decode("P3 1 1 255\n0 0 0\n", out), Errc::corrupt_data, "P5 or P6"));
  EXPECT_TRUE(fails_with(decode("", out), Errc::corrupt_data, "P5 or P6"));
  EXPECT_TRUE(fails_with(decode("P6 2 2 65535\n", out), Errc::unsupported, "16-bit RGB"));
  EXPECT_TRUE(fails_with(decode("P5 2 2 0\n", out), Errc::corrupt_data, "maxval 0"));
  EXPECT_TRUE(fails_with(decode("P5 2 2 70000\n", out), Errc::corrupt_data, "maxval 70000"));
  EXPECT_TRUE(fails_with(decode("P5 0 2 255\n", out), Errc::corrupt_data, "0x2"));
  EXPECT_TRUE(fails_with(decode("P5 2 x 255\n", out), Errc::corrupt_data, "height"));
  EXPECT_TRUE(fails_with(decode("P5 2 2", out), Errc::corrupt_data, "maxval"));
  EXPECT_TRUE(fails_with(decode("P5 2 2 255", out), Errc::corrupt_data, "whitespace"));
  EXPECT_TRUE(fails_with(decode("P5 99999999999 2 255\n", out), Errc::corrupt_data, "width"));
}

TEST(Pnm, ShortPixelsAndSmallOutput) {
  std::vector<std::byte> out(64);
  EXPECT_TRUE(fails_with(decode(std::string("P5 4 4 255\n") + std::string(15, 'a'), out), Errc::truncated,
                         "needs 16 pixel bytes but only 15"));
  EXPECT_TRUE(fails_with(decode(std::string("P5 4 4 65535\n") + std::string(31, 'a'), out), Errc::truncated,
                         "needs 32"));
  std::vector<std::byte> small(15);
  EXPECT_TRUE(fails_with(decode(std::string("P5 4 4 255\n") + std::string(16, 'a'), small), Errc::overflow,
                         "holds 15"));
}

}  // namespace
