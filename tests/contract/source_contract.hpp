// SPDX-License-Identifier: Apache-2.0
// The contract every data source keeps (FrameSource, RgbdSource, ScanSource), as one typed
// GTest suite. Each backend joins by a Case type:
//   struct Case {
//     using Source = hal::ScanSource;          // the interface
//     static std::unique_ptr<Source> make();   // a backend with >= kMinSamples samples, 2+ buffers, no loop
//     static std::size_t samples();            // how many samples it delivers before end_of_stream
//     static void check(const Sample&);        // interface-specific checks on one sample
//     static const core::FrameMeta& meta(const Sample&);
//   };
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "edgepose/core/result.hpp"
#include "edgepose/hal/component.hpp"

namespace edgepose::contract {

using core::Errc;

template <typename Case>
class SourceContract : public ::testing::Test {
 protected:
  using Source = typename Case::Source;
  static constexpr std::int64_t kTimeoutNs = 2'000'000'000;

  std::unique_ptr<Source> started() {
    auto source = Case::make();
    EXPECT_TRUE(source->configure());
    EXPECT_TRUE(source->start());
    return source;
  }
};

TYPED_TEST_SUITE_P(SourceContract);

TYPED_TEST_P(SourceContract, RealTimeCallsNeedStart) {
  auto source = TypeParam::make();
  EXPECT_EQ(source->state(), hal::LifecycleState::unconfigured);
  auto early = source->acquire(this->kTimeoutNs);
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().code, Errc::invalid_state);
  auto start_first = source->start();
  ASSERT_FALSE(start_first);
  EXPECT_EQ(start_first.error().code, Errc::invalid_state);
  ASSERT_TRUE(source->configure());
  EXPECT_EQ(source->acquire(this->kTimeoutNs).error().code, Errc::invalid_state);
  EXPECT_EQ(source->stop().error().code, Errc::invalid_state);
}

TYPED_TEST_P(SourceContract, DeliversEverySampleInOrderThenEnds) {
  auto source = this->started();
  std::uint64_t previous_seq = 0;
  for (std::size_t i = 0; i < TypeParam::samples(); ++i) {
    auto sample = source->acquire(this->kTimeoutNs);
    ASSERT_TRUE(sample) << "sample " << i << ": " << sample.error().message();
    const core::FrameMeta& meta = TypeParam::meta(*sample);
    if (i > 0) {
      EXPECT_EQ(meta.sequence, previous_seq + 1) << "sequence numbers have no gaps";
    }
    EXPECT_GT(meta.stamp.t_host_ns, 0);
    previous_seq = meta.sequence;
    TypeParam::check(*sample);
    ASSERT_TRUE(source->release(*sample));
  }
  auto end = source->acquire(this->kTimeoutNs);
  ASSERT_FALSE(end);
  EXPECT_EQ(end.error().code, Errc::end_of_stream);
  EXPECT_EQ(source->stats().delivered, TypeParam::samples());
  EXPECT_EQ(source->stats().corrupt, 0U);
  EXPECT_TRUE(source->stop());
}

TYPED_TEST_P(SourceContract, ReleasingTwiceIsRefused) {
  auto source = this->started();
  auto sample = source->acquire(this->kTimeoutNs);
  ASSERT_TRUE(sample);
  ASSERT_TRUE(source->release(*sample));
  auto again = source->release(*sample);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, Errc::invalid_argument);
}

TYPED_TEST_P(SourceContract, HoldingEveryBufferGivesBusyNotAnOverwrite) {
  auto source = this->started();
  using Sample = typename std::decay_t<decltype(*source->acquire(0))>;
  std::vector<Sample> held;
  core::Error last;
  for (std::size_t i = 0; i < 70; ++i) {  // more than BufferPool::kMaxBuffers
    auto sample = source->acquire(this->kTimeoutNs);
    if (!sample) {
      last = sample.error();
      break;
    }
    held.push_back(*sample);
  }
  ASSERT_LT(held.size(), TypeParam::samples()) << "a case must have more samples than buffers";
  EXPECT_EQ(last.code, Errc::busy);
  EXPECT_EQ(source->stats().busy, 1U);
  // Nothing was lost: after a release the next sample is the one that was refused.
  const std::uint64_t next_expected = TypeParam::meta(held.back()).sequence + 1;
  ASSERT_TRUE(source->release(held.front()));
  auto next = source->acquire(this->kTimeoutNs);
  ASSERT_TRUE(next);
  EXPECT_EQ(TypeParam::meta(*next).sequence, next_expected);
}

TYPED_TEST_P(SourceContract, RestartsAfterStop) {
  auto source = this->started();
  auto first = source->acquire(this->kTimeoutNs);
  ASSERT_TRUE(first);
  ASSERT_TRUE(source->release(*first));
  ASSERT_TRUE(source->stop());
  EXPECT_EQ(source->acquire(this->kTimeoutNs).error().code, Errc::invalid_state);
  ASSERT_TRUE(source->start());
  auto again = source->acquire(this->kTimeoutNs);
  ASSERT_TRUE(again) << again.error().message();
  EXPECT_GT(TypeParam::meta(*again).sequence, TypeParam::meta(*first).sequence);
}

REGISTER_TYPED_TEST_SUITE_P(SourceContract, RealTimeCallsNeedStart, DeliversEverySampleInOrderThenEnds,
                            ReleasingTwiceIsRefused, HoldingEveryBufferGivesBusyNotAnOverwrite, RestartsAfterStop);

}  // namespace edgepose::contract
