// SPDX-License-Identifier: Apache-2.0
// Heap allocations per acquire/release of AravisFrameSource streaming from the simulator, after
// warm-up. The counter sees every thread, so it includes Aravis's receive thread: two mallocs per
// frame there (see the boundary note below); edgepose's side adds none.
#include <gtest/gtest.h>

#include <cstdio>

#include "alloc_counter.hpp"
#include "aravis_sim.hpp"
#include "edgepose/hal/aravis/aravis_frame_source.hpp"

namespace edgepose::test {
namespace {

using hal::aravis::AravisFrameSource;

constexpr int kWarmup = 10;
constexpr int kCycles = 100;

class AravisAllocations : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!aravis::skip_reason().empty()) GTEST_SKIP() << aravis::skip_reason();
    ASSERT_TRUE(camera_.start());
  }
  aravis::FakeCamera camera_;
};

TEST_F(AravisAllocations, AcquireReleaseAllocatesNothingAfterWarmup) {
  AravisFrameSource::Config c;
  c.address = aravis::kCameraAddress;
  c.roi = {0, 0, 320, 240};
  c.frame_rate_hz = 200;
  c.buffers = 4;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  for (int i = 0; i < kWarmup; ++i) {
    auto f = aravis::next_complete(source, core::kNsPerS);
    ASSERT_TRUE(f) << f.error().message();
    ASSERT_TRUE(source.release(*f));
  }
  AllocationCounts counted;
  const std::uint64_t frames_before = source.aravis_stats().stream_frames;
  std::uint64_t frames = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < kCycles; ++i) {
      auto f = source.acquire(core::kNsPerS);
      if (!f && f.error().code == core::Errc::corrupt_data) continue;  // lost to load; requeued, counted
      ASSERT_TRUE(f) << f.error().message();
      ASSERT_TRUE(source.release(*f));
    }
    counted = scope.counted();
    frames = source.aravis_stats().stream_frames - frames_before;
  }
  std::printf("[ measured ] %d acquire/release, %llu frames received by Aravis, 320x240 @ 200 fps: "
              "%llu operator new, %llu malloc (all threads)\n",
              kCycles, static_cast<unsigned long long>(frames), static_cast<unsigned long long>(counted.news),
              static_cast<unsigned long long>(counted.mallocs));
  EXPECT_EQ(counted.news, 0U) << "edgepose's acquire/release use no operator new";
  // Allocation boundary, Aravis 0.8.26 arvgvstream.c: its receive thread g_new0()s a frame
  // record and a per-packet table for every frame and g_free()s both in _close_frame(): two
  // mallocs per received frame, in Aravis's thread. Our pool, queues and stamps add none; any
  // allocation on our side would push the count past this bound.
  EXPECT_GE(frames, static_cast<std::uint64_t>(kCycles));
  EXPECT_LE(counted.mallocs, 2 * frames) << "more than Aravis's two per frame";
}

TEST_F(AravisAllocations, ConfigureAllocatesAndTheCounterSeesIt) {
  AravisFrameSource::Config c;
  c.address = aravis::kCameraAddress;
  c.roi = {0, 0, 64, 48};
  AllocationScope scope;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure());
  EXPECT_GT(scope.counted().total(), 0U) << "opening a camera allocates (Aravis, GLib, the pool)";
}

}  // namespace
}  // namespace edgepose::test
