// SPDX-License-Identifier: Apache-2.0
/// Unit tests of read_file_into: real files, missing files, buffers too small, non-regular files.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "edgepose/hal/replay/file_bytes.hpp"

#ifndef EDGEPOSE_SHARED_DATA_DIR
#error "EDGEPOSE_SHARED_DATA_DIR must name the shared/data folder"
#endif

namespace {

using edgepose::core::Errc;
using edgepose::hal::replay::read_file_into;

const std::string kBunny = std::string(EDGEPOSE_SHARED_DATA_DIR) + "/bunny/bun0.pcd";

std::string temp_file(const char* name, const std::string& contents) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

TEST(FileBytes, ReadsARealFileWhole) {
  const auto size = static_cast<std::size_t>(std::filesystem::file_size(kBunny));
  std::vector<std::byte> buffer(size + 100);
  const auto n = read_file_into(kBunny.c_str(), buffer);
  ASSERT_TRUE(n) << n.error().message();
  EXPECT_EQ(*n, size);
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(buffer.data()), 6), "# .PCD");
}

TEST(FileBytes, ExactlyFullBufferIsEnough) {
  const std::string path = temp_file("edgepose_exact.bin", "0123456789");
  std::vector<std::byte> buffer(10);
  const auto n = read_file_into(path.c_str(), buffer);
  ASSERT_TRUE(n) << n.error().message();
  EXPECT_EQ(*n, 10U);
  std::remove(path.c_str());
}

TEST(FileBytes, EmptyFileReadsZeroBytes) {
  const std::string path = temp_file("edgepose_empty.bin", "");
  std::vector<std::byte> buffer(4);
  const auto n = read_file_into(path.c_str(), buffer);
  ASSERT_TRUE(n) << n.error().message();
  EXPECT_EQ(*n, 0U);
  std::remove(path.c_str());
}

TEST(FileBytes, MissingFileIsNotFound) {
  std::vector<std::byte> buffer(4);
  const auto n = read_file_into("/nonexistent/edgepose/scan.pcd", buffer);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, Errc::not_found);
  EXPECT_EQ(n.error().sys_errno, ENOENT);
  EXPECT_TRUE(n.error().message().starts_with("/nonexistent/edgepose/scan.pcd: cannot open"));
}

TEST(FileBytes, SmallBufferIsOverflowWithBothSizes) {
  const std::string path = temp_file("edgepose_big.bin", std::string(100, 'x'));
  std::vector<std::byte> buffer(99);
  const auto n = read_file_into(path.c_str(), buffer);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, Errc::overflow);
  EXPECT_TRUE(n.error().message().starts_with(path));
  EXPECT_NE(n.error().message().find("100 bytes, the buffer holds 99"), std::string_view::npos);
  std::remove(path.c_str());
}

TEST(FileBytes, FileWithoutSizeIsReadUntilTheEnd) {
  // /proc files report size 0, so only reading finds out how long they are.
  std::vector<std::byte> big(1 << 16);
  const auto n = read_file_into("/proc/self/status", big);
  ASSERT_TRUE(n) << n.error().message();
  EXPECT_GT(*n, 10U);
  std::vector<std::byte> small(8);
  const auto over = read_file_into("/proc/self/status", small);
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().code, Errc::overflow);
  EXPECT_NE(over.error().message().find("larger than the buffer's 8 bytes"), std::string_view::npos);
}

TEST(FileBytes, DirectoryIsIoError) {
  std::vector<std::byte> buffer(16);
  const auto n = read_file_into(EDGEPOSE_SHARED_DATA_DIR, buffer);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, Errc::io_error);
  EXPECT_EQ(n.error().sys_errno, EISDIR);
  EXPECT_TRUE(n.error().message().starts_with(EDGEPOSE_SHARED_DATA_DIR));
}

TEST(FileBytes, NullPathIsInvalidArgument) {
  std::vector<std::byte> buffer(4);
  const auto n = read_file_into(nullptr, buffer);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().code, Errc::invalid_argument);
}

}  // namespace
