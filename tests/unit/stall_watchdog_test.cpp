// SPDX-License-Identifier: Apache-2.0
#include "stall_watchdog.hpp"

#include <gtest/gtest.h>

namespace edgepose::tools {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(StallWatchdog, SilentWhileTheLoopProgresses) {
  StallWatchdog w(100 * kMs);
  for (std::int64_t t = 0; t < 1000 * kMs; t += 50 * kMs) {
    w.progress(t, StallWatchdog::Phase::acquiring);
    EXPECT_FALSE(w.check(t + 99 * kMs));
  }
  EXPECT_EQ(w.trips(), 0u);
}

TEST(StallWatchdog, StuckEstimatingIsAFaultReportedOnce) {
  StallWatchdog w(100 * kMs);
  w.progress(0, StallWatchdog::Phase::estimating);
  EXPECT_FALSE(w.check(100 * kMs));
  EXPECT_EQ(w.check(101 * kMs), core::PoseStatus::fault);
  EXPECT_FALSE(w.check(500 * kMs));  // same stall
  EXPECT_EQ(w.trips(), 1u);
}

TEST(StallWatchdog, StuckAcquiringIsLostAndANewStallTripsAgain) {
  StallWatchdog w(100 * kMs);
  w.progress(0, StallWatchdog::Phase::acquiring);
  EXPECT_EQ(w.check(200 * kMs), core::PoseStatus::lost);
  w.progress(300 * kMs, StallWatchdog::Phase::estimating);
  EXPECT_FALSE(w.check(350 * kMs));
  EXPECT_EQ(w.check(450 * kMs), core::PoseStatus::fault);
  EXPECT_EQ(w.trips(), 2u);
}

}  // namespace
}  // namespace edgepose::tools
