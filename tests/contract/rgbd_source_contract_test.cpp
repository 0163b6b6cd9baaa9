// SPDX-License-Identifier: Apache-2.0
// RgbdSource contract against the mock and the colour+depth folder replay (real Redwood frames).
#include <filesystem>

#include "edgepose/hal/mock/mock_rgbd_source.hpp"
#include "edgepose/hal/replay/rgbd_folder_source.hpp"
#include "source_contract.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using hal::RgbdFrame;
using hal::RgbdSource;

struct RgbdChecks {
  using Source = RgbdSource;
  static const core::FrameMeta& meta(const RgbdFrame& f) { return f.depth.meta; }
  static void check(const RgbdFrame& f) {
    ASSERT_FALSE(f.color.empty());
    ASSERT_FALSE(f.depth.empty());
    EXPECT_EQ(f.color.width, f.depth.width);
    EXPECT_EQ(f.color.height, f.depth.height);
    EXPECT_EQ(f.color.meta.sequence, f.depth.meta.sequence) << "a pair shares one sequence number";
    EXPECT_GT(f.intrinsics.fx, 0);
    EXPECT_GT(f.depth.depth_scale_m, 0);
  }
};

struct MockCase : RgbdChecks {
  static std::size_t samples() { return 3; }
  static std::unique_ptr<RgbdSource> make() {
    hal::mock::MockRgbdSource::Config c;
    for (unsigned i = 0; i < 3; ++i) c.pairs.push_back(hal::mock::make_test_rgbd(32, 24, static_cast<std::uint16_t>(1000 + i), i));
    c.script = hal::mock::MockScript::samples(3);
    c.intrinsics = {30, 30, 16, 12, 32, 24};
    c.buffers = 2;
    return std::make_unique<hal::mock::MockRgbdSource>(std::move(c));
  }
};

struct RedwoodCase : RgbdChecks {
  static std::size_t samples() { return 5; }
  static std::unique_ptr<RgbdSource> make() {
    hal::replay::RgbdFolderSource::Config c;
    c.path = test::shared_data("rgbd_redwood");
    c.intrinsics = {525.0, 525.0, 319.5, 239.5, 640, 480};  // camera_primesense.json
    c.buffers = 2;
    return std::make_unique<hal::replay::RgbdFolderSource>(std::move(c));
  }
  static void check(const RgbdFrame& f) {
    RgbdChecks::check(f);
    EXPECT_EQ(f.depth.width, 640U);
    // A living room seen by a PrimeSense: the centre pixel has a return between 0.5 and 5 m.
    const double z_m = f.depth.at(320, 240) * double{f.depth.depth_scale_m};
    EXPECT_GT(z_m, 0.5);
    EXPECT_LT(z_m, 5.0);
  }
};

#ifdef EDGEPOSE_HAVE_IMAGE_CODECS
using RgbdCases = ::testing::Types<MockCase, RedwoodCase>;
#else
using RgbdCases = ::testing::Types<MockCase>;
#endif
INSTANTIATE_TYPED_TEST_SUITE_P(Rgbd, SourceContract, RgbdCases);

TEST(RgbdSourceReplay, MismatchedPairCountsAreRefused) {
  const std::string d = test::scratch_dir("rgbd-mismatch");
  std::filesystem::create_directories(d + "/color");
  std::filesystem::create_directories(d + "/depth");
  test::write_pnm(d + "/color/0.ppm", 8, 8, 3, 0);
  test::write_pnm(d + "/color/1.ppm", 8, 8, 3, 1);
  test::write_pnm(d + "/depth/0.pgm", 8, 8, 1, 0);
  hal::replay::RgbdFolderSource::Config c;
  c.path = d;
  c.intrinsics = {8, 8, 4, 4, 8, 8};
  hal::replay::RgbdFolderSource source(c);
  auto r = source.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, core::Errc::invalid_config);
  EXPECT_NE(r.error().message().find("2 colour images but 1 depth"), std::string_view::npos);
}

}  // namespace
}  // namespace edgepose::contract
