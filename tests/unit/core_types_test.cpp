// SPDX-License-Identifier: Apache-2.0
// Core vocabulary: Error/Result, StaticVector, BufferPool, PoseMsg, time stamps.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>

#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/core/pose.hpp"
#include "edgepose/core/result.hpp"
#include "edgepose/core/static_vector.hpp"
#include "edgepose/core/time.hpp"

namespace edgepose::core {
namespace {

TEST(Error, FormatsDetailCodeAndPlace) {
  const Error e = make_error(Errc::truncated, "pcd_reader", "%s: %d bytes short", "scan.pcd", 12);
  EXPECT_EQ(e.message(), "scan.pcd: 12 bytes short");
  char buf[128];
  EXPECT_EQ(format_error(e, buf, sizeof buf), "scan.pcd: 12 bytes short [truncated in pcd_reader]");
}

TEST(Error, LongDetailsAreTruncatedNotOverflowed) {
  const std::string long_name(1000, 'x');
  const Error e = make_error(Errc::not_found, "t", "%s", long_name.c_str());
  EXPECT_EQ(e.message().size(), Error::kDetailCapacity - 1);
  char small[8];
  EXPECT_EQ(format_error(e, small, sizeof small).size(), 7U);
}

TEST(Error, SysErrorsAppendTheErrnoText) {
  const Error e = make_sys_error(Errc::io_error, ENOENT, "file", "%s: cannot open", "a.bin");
  EXPECT_EQ(e.sys_errno, ENOENT);
  EXPECT_NE(e.message().find("No such file"), std::string_view::npos) << e.message();
}

Result<int> half(int v) {
  if (v % 2 != 0) return fail(make_error(Errc::invalid_argument, "half", "%d is odd", v));
  return v / 2;
}

Status quarter(int v, int& out) {
  auto h = half(v);
  EDGEPOSE_TRY(h);
  auto q = half(*h);
  EDGEPOSE_TRY(q);
  out = *q;
  return {};
}

TEST(Result, TryPropagatesTheFirstError) {
  int out = 0;
  EXPECT_TRUE(quarter(8, out));
  EXPECT_EQ(out, 2);
  auto r = quarter(6, out);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message(), "3 is odd");
}

TEST(StaticVector, DropsPastCapacityAndReportsIt) {
  StaticVector<std::string, 3> v;
  EXPECT_TRUE(v.push_back("a"));
  EXPECT_TRUE(v.emplace_back(3, 'b'));
  EXPECT_TRUE(v.push_back("c"));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back("d"));
  ASSERT_EQ(v.size(), 3U);
  EXPECT_EQ(v[1], "bbb");
  EXPECT_EQ(v.back(), "c");
  v.pop_back();
  EXPECT_EQ(v.size(), 2U);
  StaticVector<std::string, 3> copy = v;
  v.clear();
  EXPECT_TRUE(v.empty());
  ASSERT_EQ(copy.size(), 2U);
  EXPECT_EQ(copy[0], "a");
  std::size_t n = 0;
  for (const auto& s : copy) n += s.size();
  EXPECT_EQ(n, 4U);
}

TEST(BufferPool, LendsEachBufferOnceAndRefusesDoubleRelease) {
  BufferPool pool;
  EXPECT_EQ(pool.acquire().error().code, Errc::invalid_state);
  ASSERT_TRUE(pool.configure(3, 100));
  EXPECT_GE(pool.bytes_each(), 100U);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pool.buffer(0).data()) % 64, 0U) << "64-byte aligned";
  auto a = pool.acquire();
  auto b = pool.acquire();
  auto c = pool.acquire();
  ASSERT_TRUE(a && b && c);
  EXPECT_NE(*a, *b);
  EXPECT_EQ(pool.acquire().error().code, Errc::busy);
  EXPECT_EQ(pool.in_use(), 3U);
  ASSERT_TRUE(pool.release(*b));
  EXPECT_EQ(pool.release(*b).error().code, Errc::invalid_argument);
  EXPECT_EQ(pool.release(99).error().code, Errc::invalid_argument);
  auto again = pool.acquire();
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, *b);
}

TEST(BufferPool, RejectsImpossibleSizes) {
  BufferPool pool;
  EXPECT_EQ(pool.configure(0, 10).error().code, Errc::invalid_argument);
  EXPECT_EQ(pool.configure(BufferPool::kMaxBuffers + 1, 10).error().code, Errc::invalid_argument);
  EXPECT_EQ(pool.configure(2, 0).error().code, Errc::invalid_argument);
}

TEST(BufferPool, ProducerAndConsumerThreadsNeverShareABuffer) {
  BufferPool pool;
  ASSERT_TRUE(pool.configure(4, 64));
  std::atomic<int> lent[4] = {};
  std::atomic<bool> overlap{false};
  auto worker = [&] {
    for (int i = 0; i < 20000; ++i) {
      auto id = pool.acquire();
      if (!id) continue;
      if (lent[*id].fetch_add(1) != 0) overlap = true;
      lent[*id].fetch_sub(1);
      (void)pool.release(*id);
    }
  };
  std::thread t1(worker), t2(worker);
  t1.join();
  t2.join();
  EXPECT_FALSE(overlap.load());
  EXPECT_EQ(pool.in_use(), 0U);
}

TEST(PoseMsg, DefaultsSayNothingIsKnown) {
  const PoseMsg p;
  EXPECT_EQ(p.status, PoseStatus::lost) << "a default message never claims a fresh pose";
  EXPECT_FALSE(p.usable());
  EXPECT_FALSE(p.has_covariance());
  EXPECT_EQ(p.parent.view(), "world");
}

TEST(PoseMsg, FrameNamesTruncateToCapacity) {
  const FrameName n(std::string(100, 'f'));
  EXPECT_EQ(n.view().size(), FrameName::kCapacity);
  EXPECT_EQ(FrameName("cam"), FrameName(std::string_view("cam")));
}

TEST(PoseMsg, StatusNamesAreStable) {
  EXPECT_EQ(to_string(PoseStatus::ok), "ok");
  EXPECT_EQ(to_string(PoseStatus::no_target), "no_target");
  EXPECT_EQ(to_string(PoseStatus::degenerate), "degenerate");
  EXPECT_EQ(to_string(PoseStatus::lost), "lost");
  EXPECT_EQ(to_string(PoseStatus::fault), "fault");
}

TEST(Time, MonotonicClockAdvances) {
  const std::int64_t a = monotonic_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_GE(monotonic_now_ns() - a, 2 * kNsPerMs);
}

}  // namespace
}  // namespace edgepose::core
