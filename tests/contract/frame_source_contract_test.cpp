// SPDX-License-Identifier: Apache-2.0
// FrameSource contract against the mock and the image-folder replay (PNM; real JPEGs with OpenCV).
#include "edgepose/hal/mock/mock_frame_source.hpp"
#include "edgepose/hal/replay/image_file.hpp"
#include "edgepose/hal/replay/image_folder_frame_source.hpp"
#include "source_contract.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using hal::Frame;
using hal::FrameSource;

struct FrameChecks {
  using Source = FrameSource;
  static const core::FrameMeta& meta(const Frame& f) { return f.image.meta; }
  static void check(const Frame& f) {
    ASSERT_FALSE(f.image.empty());
    EXPECT_GE(f.image.stride_bytes, f.image.width * core::bytes_per_pixel(f.image.format));
  }
};

struct MockCase : FrameChecks {
  static std::size_t samples() { return 4; }
  static std::unique_ptr<FrameSource> make() {
    hal::mock::MockFrameSource::Config c;
    for (unsigned i = 0; i < 4; ++i) c.images.push_back(hal::mock::make_test_image(64, 48, core::PixelFormat::mono8, i));
    c.script = hal::mock::MockScript::samples(4);
    c.buffers = 2;
    return std::make_unique<hal::mock::MockFrameSource>(std::move(c));
  }
};

std::unique_ptr<FrameSource> folder(const std::string& path) {
  hal::replay::ImageFolderFrameSource::Config c;
  c.path = path;
  c.buffers = 2;
  return std::make_unique<hal::replay::ImageFolderFrameSource>(std::move(c));
}

struct PnmCase : FrameChecks {
  static std::size_t samples() { return 3; }
  static std::unique_ptr<FrameSource> make() {
    static const std::string dir = [] {
      const std::string d = test::scratch_dir("contract-pnm");
      for (unsigned i = 0; i < 3; ++i) test::write_pnm(d + "/frame" + std::to_string(i) + ".ppm", 80, 60, 3, i);
      return d;
    }();
    return folder(dir);
  }
  static void check(const Frame& f) {
    FrameChecks::check(f);
    EXPECT_EQ(f.image.format, core::PixelFormat::rgb8);
    // The written pattern: pixel (x, y) = x + y + seed, seed = the frame's index.
    const auto seed = static_cast<unsigned>(f.image.meta.sequence % 3);
    EXPECT_EQ(static_cast<unsigned>(f.image.row(5)[7 * 3]), (7 + 5 + seed) & 0xFFU);
  }
};

struct JpegCase : FrameChecks {
  static std::size_t samples() { return 5; }
  static std::unique_ptr<FrameSource> make() { return folder(test::shared_data("rgbd_redwood/color")); }
  static void check(const Frame& f) {
    FrameChecks::check(f);
    EXPECT_EQ(f.image.width, 640U);
    EXPECT_EQ(f.image.height, 480U);
    EXPECT_EQ(f.image.format, core::PixelFormat::bgr8);
  }
};

#ifdef EDGEPOSE_HAVE_IMAGE_CODECS
using FrameCases = ::testing::Types<MockCase, PnmCase, JpegCase>;
#else
using FrameCases = ::testing::Types<MockCase, PnmCase>;
#endif
INSTANTIATE_TYPED_TEST_SUITE_P(Frame, SourceContract, FrameCases);

TEST(FrameSourceReplay, WithoutCodecsACompressedImageIsAClearError) {
  if (hal::replay::image_codecs_available()) {
    auto source = folder(test::shared_data("rgbd_redwood/color"));
    EXPECT_TRUE(source->configure());
  } else {
    auto source = folder(test::shared_data("rgbd_redwood/color"));
    auto r = source->configure();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, core::Errc::unsupported);
  }
}

TEST(FrameSourceReplay, AFolderWithoutImagesIsRefusedAtConfigure) {
  auto source = folder(test::scratch_dir("empty-images"));
  auto r = source->configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, core::Errc::invalid_config);
  EXPECT_NE(r.error().message().find("empty-images"), std::string_view::npos);
}

TEST(FrameSourceReplay, ATruncatedImageIsCountedNotDelivered) {
  const std::string d = test::scratch_dir("truncated-pnm");
  test::write_pnm(d + "/a.pgm", 32, 32, 1, 0);
  test::write_bytes(d + "/b.pgm", test::read_bytes(d + "/a.pgm").substr(0, 200));
  auto source = folder(d);
  ASSERT_TRUE(source->configure() && source->start());
  auto a = source->acquire(0);
  ASSERT_TRUE(a);
  auto b = source->acquire(0);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, core::Errc::truncated);
  EXPECT_NE(b.error().message().find("b.pgm"), std::string_view::npos);
  EXPECT_EQ(source->stats().corrupt, 1U);
}

}  // namespace
}  // namespace edgepose::contract
