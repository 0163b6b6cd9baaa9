// SPDX-License-Identifier: Apache-2.0
// BlockIdTracker: frames lost between GVSP block ids. The expected gaps are counted by hand from
// the rule in the GigE Vision standard: 16-bit block ids run 1 .. 65535 and 0 is never used, so
// the id after 65535 is 1.
#include <gtest/gtest.h>

#include "edgepose/hal/aravis/block_id_tracker.hpp"

namespace edgepose::hal::aravis {
namespace {

TEST(AravisBlockIdTracker, ConsecutiveIdsLoseNothing) {
  BlockIdTracker t;
  EXPECT_EQ(t.observe(7), 0U) << "the first id has no predecessor";
  EXPECT_EQ(t.observe(8), 0U);
  EXPECT_EQ(t.observe(9), 0U);
  EXPECT_EQ(t.resyncs(), 0U);
}

TEST(AravisBlockIdTracker, SkippedIdsAreCounted) {
  BlockIdTracker t;
  t.observe(100);
  EXPECT_EQ(t.observe(103), 2U);  // 101 and 102 never came
  EXPECT_EQ(t.observe(104), 0U);
}

TEST(AravisBlockIdTracker, SixteenBitIdsWrapFrom65535To1) {
  BlockIdTracker t;
  t.observe(65534);
  EXPECT_EQ(t.observe(65535), 0U);
  EXPECT_EQ(t.observe(1), 0U) << "0 is skipped by the standard, not a lost frame";
  EXPECT_EQ(t.observe(2), 0U);
  EXPECT_EQ(t.resyncs(), 0U);
}

TEST(AravisBlockIdTracker, GapsAcrossTheWrapAreCounted) {
  BlockIdTracker t;
  t.observe(65533);
  EXPECT_EQ(t.observe(2), 3U);  // 65534, 65535, 1 lost (0 does not exist)
  t.observe(65535);             // far back: a resync, not 65531 losses
  EXPECT_EQ(t.resyncs(), 1U);
  EXPECT_EQ(t.observe(3), 2U);  // 1 and 2 lost
}

TEST(AravisBlockIdTracker, ACameraThatRestartsCountsAResyncNotAHugeDrop) {
  BlockIdTracker t;
  t.observe(10000);
  EXPECT_EQ(t.observe(1), 0U) << "65535 - 9999 ids ahead is more than half the ring: behind";
  EXPECT_EQ(t.resyncs(), 1U);
  EXPECT_EQ(t.observe(1), 0U) << "a repeated id is a resync too";
  EXPECT_EQ(t.resyncs(), 2U);
}

TEST(AravisBlockIdTracker, ResetForgetsThePreviousId) {
  BlockIdTracker t;
  t.observe(10);
  t.reset();
  EXPECT_EQ(t.observe(500), 0U);
  EXPECT_EQ(t.resyncs(), 0U);
}

TEST(AravisBlockIdTracker, SixtyFourBitIdsDoNotWrapAt16Bits) {
  BlockIdTracker t(BlockIdTracker::Width::bits64);
  t.observe(65535);
  EXPECT_EQ(t.observe(65536), 0U);
  EXPECT_EQ(t.observe(65540), 3U);
  EXPECT_EQ(t.observe(1), 0U);
  EXPECT_EQ(t.resyncs(), 1U);
}

}  // namespace
}  // namespace edgepose::hal::aravis
