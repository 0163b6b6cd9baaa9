// SPDX-License-Identifier: Apache-2.0
// Garbled input never crashes a parser: thousands of deterministic mutations (byte flips,
// cuts, spliced digits) of real files, each either parsed into finite points within capacity
// or refused with an error that names the file. Run under ASan/valgrind this also catches
// out-of-bounds reads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "edgepose/hal/replay/point_cloud_file.hpp"
#include "test_files.hpp"

namespace edgepose::hal::replay {
namespace {

constexpr int kMutationsPerFile = 1500;
constexpr std::size_t kCapacity = 2000;

std::vector<std::byte> to_bytes(const std::string& s) {
  std::vector<std::byte> b(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) b[i] = static_cast<std::byte>(s[i]);
  return b;
}

std::vector<std::byte> mutate(std::vector<std::byte> b, std::mt19937& rng) {
  if (b.empty()) return b;
  std::uniform_int_distribution<std::size_t> pos(0, b.size() - 1);
  switch (rng() % 4) {
    case 0:  // flip a few bytes anywhere
      for (int i = 0; i < 1 + static_cast<int>(rng() % 4); ++i) b[pos(rng)] = static_cast<std::byte>(rng());
      break;
    case 1:  // cut the file short
      b.resize(pos(rng));
      break;
    case 2:  // splice a digit or a separator into the header region
      b[std::min<std::size_t>(pos(rng), 400) % b.size()] = static_cast<std::byte>("0123456789 -.\n"[rng() % 14]);
      break;
    default:  // duplicate a run (wrong sizes, repeated header lines)
    {
      const std::size_t at = pos(rng);
      const std::size_t n = std::min<std::size_t>(b.size() - at, 1 + rng() % 64);
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at),
               b.begin() + static_cast<std::ptrdiff_t>(at + n));
    }
  }
  return b;
}

void survive_mutations(const std::string& name, CloudFormat format, const std::string& original, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<core::Point> out(kCapacity);
  std::vector<std::byte> scratch(kCapacity * 64);
  const std::vector<std::byte> base = to_bytes(original);
  int parsed = 0;
  int refused = 0;
  for (int i = 0; i < kMutationsPerFile; ++i) {
    // Exactly sized, so any read past the end is a read past the allocation.
    const std::vector<std::byte> input = mutate(base, rng);
    auto r = parse_point_cloud(format, input, out, scratch, name.c_str());
    if (r) {
      ++parsed;
      ASSERT_LE(r->points_stored, kCapacity);
      for (std::size_t k = 0; k < r->points_stored; ++k) {
        ASSERT_TRUE(std::isfinite(out[k].x_m) && std::isfinite(out[k].y_m) && std::isfinite(out[k].z_m)) << name << " #" << i;
      }
    } else {
      ++refused;
      ASSERT_EQ(r.error().message().rfind(name, 0), 0U) << "error names the file: " << r.error().message();
    }
  }
  EXPECT_GT(refused, kMutationsPerFile / 20) << "mutations must actually break some files";
  EXPECT_GT(parsed + refused, 0);
}

TEST(PointCloudMutations, AsciiPcd) {
  survive_mutations("bun0.pcd", CloudFormat::pcd, test::read_bytes(test::shared_data("bunny/bun0.pcd")), 1);
}

TEST(PointCloudMutations, BinaryPly) {
  survive_mutations("knot.ply", CloudFormat::ply, test::read_bytes(test::shared_data("rgbd_redwood/knot.ply")), 2);
}

TEST(PointCloudMutations, AsciiPly) {
  const std::string path = test::scratch_dir("mutation-ply") + "/bun4.ply";
  test::write_ascii_ply(path, test::load_cloud(test::shared_data("bunny/bun4.pcd")));
  survive_mutations("bun4.ply", CloudFormat::ply, test::read_bytes(path), 3);
}

TEST(PointCloudMutations, BinaryPcdHead) {
  // The first 1000 points of a real binary scan, with its header rewritten to match.
  std::string pcd = test::read_bytes(test::shared_data("lidar_pair_outdoor/251370668.pcd"));
  const std::size_t data = pcd.find("DATA binary\n") + 12;
  std::string head = pcd.substr(0, data);
  for (const char* key : {"WIDTH 69088", "POINTS 69088"}) {
    const std::size_t at = head.find(key);
    head.replace(at, std::string(key).size(), std::string(key).substr(0, std::string(key).find(' ')) + " 1000");
  }
  survive_mutations("outdoor.pcd", CloudFormat::pcd, head + pcd.substr(data, 1000 * 16), 4);
}

TEST(PointCloudMutations, Kitti) {
  const std::string path = test::scratch_dir("mutation-kitti") + "/bun0.bin";
  test::write_kitti_bin(path, test::load_cloud(test::shared_data("bunny/bun0.pcd")));
  survive_mutations("bun0.bin", CloudFormat::kitti_bin, test::read_bytes(path), 5);
}

}  // namespace
}  // namespace edgepose::hal::replay
