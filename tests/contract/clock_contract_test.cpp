// SPDX-License-Identifier: Apache-2.0
// Clock contract against the steady (CLOCK_MONOTONIC) clock and the mock clock.
#include <gtest/gtest.h>

#include <functional>

#include "edgepose/hal/clock.hpp"
#include "edgepose/hal/mock/mock_clock.hpp"

namespace edgepose::contract {
namespace {

struct ClockCase {
  std::string name;
  std::function<std::unique_ptr<hal::Clock>()> make;
  friend void PrintTo(const ClockCase& c, std::ostream* os) { *os << c.name; }
};

class ClockContract : public ::testing::TestWithParam<ClockCase> {};

TEST_P(ClockContract, NeverGoesBackwards) {
  auto clock = GetParam().make();
  std::int64_t last = clock->now_ns();
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = clock->now_ns();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST_P(ClockContract, SleepUntilReturnsAtOrAfterTheDeadline) {
  auto clock = GetParam().make();
  const std::int64_t deadline = clock->now_ns() + 2'000'000;  // 2 ms
  clock->sleep_until_ns(deadline);
  EXPECT_GE(clock->now_ns(), deadline);
  const std::int64_t before = clock->now_ns();
  clock->sleep_until_ns(before - 1'000'000'000);  // already past: returns at once
  EXPECT_GE(clock->now_ns(), before);
}

INSTANTIATE_TEST_SUITE_P(Backends, ClockContract,
                         ::testing::Values(ClockCase{"steady", [] { return std::make_unique<hal::SteadyClock>(); }},
                                           ClockCase{"mock", [] { return std::make_unique<hal::mock::MockClock>(1000); }}),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(MockClock, MovesOnlyWhenTold) {
  hal::mock::MockClock clock(5);
  EXPECT_EQ(clock.now_ns(), 5);
  clock.advance_ns(10);
  EXPECT_EQ(clock.now_ns(), 15);
  clock.sleep_until_ns(100);
  EXPECT_EQ(clock.now_ns(), 100);
}

}  // namespace
}  // namespace edgepose::contract
