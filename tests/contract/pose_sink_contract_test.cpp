// SPDX-License-Identifier: Apache-2.0
// PoseSink contract against the mock recorder and the pose-file recorder (CSV and KITTI).
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "edgepose/hal/mock/mock_pose_sink.hpp"
#include "edgepose/hal/replay/pose_file_sink.hpp"
#include "test_files.hpp"

namespace edgepose::contract {
namespace {

using core::Errc;
using hal::PoseSink;

struct SinkCase {
  std::string name;
  std::function<std::unique_ptr<PoseSink>()> make;
  friend void PrintTo(const SinkCase& c, std::ostream* os) { *os << c.name; }
};

class PoseSinkContract : public ::testing::TestWithParam<SinkCase> {};

core::PoseMsg pose(std::uint64_t seq, core::PoseStatus status) {
  core::PoseMsg p;
  p.sequence = seq;
  p.status = status;
  p.T_parent_child.translation() = Eigen::Vector3d(1.0 + static_cast<double>(seq), 2, 3);
  return p;
}

TEST_P(PoseSinkContract, PublishNeedsStart) {
  auto sink = GetParam().make();
  EXPECT_EQ(sink->publish(pose(0, core::PoseStatus::ok)).error().code, Errc::invalid_state);
  ASSERT_TRUE(sink->configure());
  EXPECT_EQ(sink->publish(pose(0, core::PoseStatus::ok)).error().code, Errc::invalid_state);
  EXPECT_EQ(sink->stats().published, 0U);
}

TEST_P(PoseSinkContract, CountsWhatItPublishesAndStopsCleanly) {
  auto sink = GetParam().make();
  ASSERT_TRUE(sink->configure() && sink->start());
  for (std::uint64_t i = 0; i < 10; ++i) ASSERT_TRUE(sink->publish(pose(i, core::PoseStatus::ok)));
  const hal::SinkStats st = sink->stats();
  EXPECT_EQ(st.published, 10U);
  EXPECT_EQ(st.failed, 0U);
  ASSERT_TRUE(sink->stop());
  EXPECT_EQ(sink->publish(pose(11, core::PoseStatus::ok)).error().code, Errc::invalid_state);
  ASSERT_TRUE(sink->start()) << "a stopped sink can start again";
}

TEST_P(PoseSinkContract, AStatusOnlyMessageIsAcceptedButNeverCountedAsAPose) {
  auto sink = GetParam().make();
  ASSERT_TRUE(sink->configure() && sink->start());
  ASSERT_TRUE(sink->publish(pose(0, core::PoseStatus::lost)));
  const hal::SinkStats st = sink->stats();
  EXPECT_EQ(st.published + st.dropped, 1U) << "handed on with its status, or dropped and counted";
  EXPECT_EQ(st.failed, 0U);
}

std::string scratch_file(const std::string& name) { return test::scratch_dir("sinks-" + name) + "/poses.txt"; }

INSTANTIATE_TEST_SUITE_P(
    Backends, PoseSinkContract,
    ::testing::Values(
        SinkCase{"mock", [] { return std::make_unique<hal::mock::MockPoseSink>(hal::mock::MockPoseSink::Config{64}); }},
        SinkCase{"pose_file_csv",
                 [] {
                   return std::make_unique<hal::replay::PoseFileSink>(
                       hal::replay::PoseFileSink::Config{scratch_file("csv"), hal::replay::PoseFileSink::Format::csv, false});
                 }},
        SinkCase{"pose_file_kitti",
                 [] {
                   return std::make_unique<hal::replay::PoseFileSink>(hal::replay::PoseFileSink::Config{
                       scratch_file("kitti"), hal::replay::PoseFileSink::Format::kitti, false});
                 }}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(MockPoseSink, RecordsInOrderAndDropsBeyondCapacity) {
  hal::mock::MockPoseSink sink({3});
  ASSERT_TRUE(sink.configure() && sink.start());
  for (std::uint64_t i = 0; i < 5; ++i) (void)sink.publish(pose(i, core::PoseStatus::ok));
  ASSERT_EQ(sink.recorded().size(), 3U);
  EXPECT_EQ(sink.recorded()[2].sequence, 2U);
  EXPECT_EQ(sink.stats().dropped, 2U);
}

TEST(MockPoseSink, InjectedFailuresAreReturnedAndCounted) {
  hal::mock::MockPoseSink sink({8});
  ASSERT_TRUE(sink.configure() && sink.start());
  sink.fail_next(2, Errc::disconnected);
  EXPECT_EQ(sink.publish(pose(0, core::PoseStatus::ok)).error().code, Errc::disconnected);
  EXPECT_EQ(sink.publish(pose(1, core::PoseStatus::ok)).error().code, Errc::disconnected);
  EXPECT_TRUE(sink.publish(pose(2, core::PoseStatus::ok)));
  EXPECT_EQ(sink.stats().failed, 2U);
  EXPECT_EQ(sink.stats().published, 1U);
}

TEST(PoseFileSink, KittiRowsAreTheRowMajorTopOfTheMatrix) {
  const std::string path = scratch_file("kitti-rows");
  hal::replay::PoseFileSink sink({path, hal::replay::PoseFileSink::Format::kitti, false});
  ASSERT_TRUE(sink.configure() && sink.start());
  core::PoseMsg p = pose(0, core::PoseStatus::ok);
  p.T_parent_child.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ASSERT_TRUE(sink.publish(p));
  ASSERT_TRUE(sink.publish(pose(1, core::PoseStatus::lost)));  // not a pose: not a row
  ASSERT_TRUE(sink.stop());
  std::istringstream in(test::read_bytes(path));
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  ASSERT_EQ(v.size(), 12U) << "one row for the one usable pose";
  EXPECT_NEAR(v[0], std::cos(0.5), 1e-8);
  EXPECT_NEAR(v[1], -std::sin(0.5), 1e-8);
  EXPECT_NEAR(v[3], 1.0, 1e-8);
  EXPECT_NEAR(v[7], 2.0, 1e-8);
  EXPECT_NEAR(v[11], 3.0, 1e-8);
  EXPECT_EQ(sink.stats().dropped, 1U);
}

TEST(PoseFileSink, AnUnwritablePathFailsAtConfigureNamingIt) {
  hal::replay::PoseFileSink sink({"/nonexistent/dir/poses.csv", hal::replay::PoseFileSink::Format::csv, false});
  auto r = sink.configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::io_error);
  EXPECT_NE(r.error().message().find("/nonexistent/dir/poses.csv"), std::string_view::npos);
}

}  // namespace
}  // namespace edgepose::contract
