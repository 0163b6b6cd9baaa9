// SPDX-License-Identifier: Apache-2.0
// FrameSource contract for AravisFrameSource against the GigE Vision simulator on loopback (in
// this binary's private network namespace). A camera streams forever; with frame_count = 5 the
// source ends each start() after five frames, which is the shape the typed suite needs.
#include <memory>

#include "aravis_sim.hpp"
#include "edgepose/hal/aravis/aravis_frame_source.hpp"
#include "source_contract.hpp"

namespace edgepose::contract {
namespace {

using hal::Frame;
using hal::FrameSource;
using hal::aravis::AravisFrameSource;

test::aravis::FakeCamera& simulator() {
  static test::aravis::FakeCamera camera;  // one for the whole binary, stopped at exit
  static const bool started = camera.start();
  EXPECT_TRUE(started) << "arv-fake-gv-camera-0.8 did not answer GVCP";
  return camera;
}

struct AravisCase {
  using Source = FrameSource;
  static std::size_t samples() { return 5; }
  static std::unique_ptr<FrameSource> make() {
    simulator();
    AravisFrameSource::Config c;
    c.address = test::aravis::kCameraAddress;
    c.roi = {0, 0, 96, 64};
    c.frame_rate_hz = 100;
    c.buffers = 2;
    c.frame_count = samples();
    return std::make_unique<AravisFrameSource>(c);
  }
  static const core::FrameMeta& meta(const Frame& f) { return f.image.meta; }
  static void check(const Frame& f) {
    ASSERT_FALSE(f.image.empty());
    EXPECT_EQ(f.image.width, 96U);
    EXPECT_EQ(f.image.height, 64U);
    EXPECT_EQ(f.image.stride_bytes, 96U);
    EXPECT_EQ(f.image.format, core::PixelFormat::mono8);
    EXPECT_EQ(f.image.meta.stamp.base, core::TimeBase::sensor);
  }
};

using AravisCases = ::testing::Types<AravisCase>;
INSTANTIATE_TYPED_TEST_SUITE_P(Aravis, SourceContract, AravisCases);

}  // namespace
}  // namespace edgepose::contract
