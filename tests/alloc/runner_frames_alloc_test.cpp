// SPDX-License-Identifier: Apache-2.0
// The runner's own loop allocates nothing per frame: the same board run for 20 and for 520
// frames makes the same number of heap allocations (thread start, first publish and teardown
// are per run, not per frame). The input is an in-memory camera and an allocation-free
// estimator, so every allocation counted is the runner's or the pose-file sink's.
#include <gtest/gtest.h>

#include <array>
#include <atomic>

#include "alloc_counter.hpp"
#include "runner.hpp"
#include "test_files.hpp"

namespace edgepose::tools {
namespace {

class MemoryCamera final : public hal::Component {
 public:
  std::string_view backend() const noexcept override { return "memory"; }

 private:
  core::Status on_configure() override { return {}; }
};

// Hands out one fixed image every turn and "estimates" its mean grey level as x (so the
// estimate depends on the frame); frame and sequence bookkeeping like a real source.
class MemoryInput final : public PipelineInput {
 public:
  hal::Component& source() noexcept override { return camera_; }
  core::Status configure() override { return camera_.configure(); }
  hal::SourceStats stats() const noexcept override { return stats_; }
  core::Status acquire(std::int64_t) noexcept override {
    held_ = core::monotonic_now_ns();
    ++stats_.delivered;
    return {};
  }
  std::int64_t held_host_ns() const noexcept override { return held_; }
  core::PoseMsg estimate(std::uint64_t sequence) noexcept override {
    core::PoseMsg pose;
    pose.parent = "cam";
    pose.child = "target";
    pose.sequence = sequence;
    pose.status = core::PoseStatus::ok;
    pose.t_capture_ns = held_;
    unsigned sum = 0;
    for (std::uint8_t v : pixels_) sum += v;
    pose.T_parent_child.translation().x() = sum / static_cast<double>(pixels_.size());
    return pose;
  }
  void release() noexcept override {}

 private:
  MemoryCamera camera_;
  hal::SourceStats stats_;
  std::int64_t held_ = 0;
  std::array<std::uint8_t, 64> pixels_{};
};

std::uint64_t allocations_for(std::size_t frames) {
  Board board;
  board.name = "alloc";
  board.estimator.kind = "planar-target";
  board.estimator.input = "cam";
  OutputSpec out;
  out.kind = "pose-file";
  out.path = test::scratch_dir("runner-frames-alloc") + "/poses-" + std::to_string(frames) + ".csv";
  out.format = "csv";
  board.outputs.push_back(out);
  auto runner = Runner::build(board, std::make_unique<MemoryInput>());
  EXPECT_TRUE(runner) << runner.error().message();
  if (!runner) return 0;
  const std::atomic<bool> stop{false};
  test::AllocationScope scope(false);  // the thread's start and the sinks' own code are not Eigen
  auto summary = (*runner)->run(stop, frames, nullptr);
  const std::uint64_t n = scope.counted().total();
  EXPECT_TRUE(summary);
  EXPECT_EQ(summary->frames, frames);
  return n;
}

TEST(RunnerFramesAlloc, NoAllocationPerFrame) {
  (void)allocations_for(5);  // warm-up: lazily created library state (locale, stdio)
  const std::uint64_t few = allocations_for(20);
  const std::uint64_t many = allocations_for(520);
  std::printf("runner run(): %llu allocations for 20 frames, %llu for 520\n", static_cast<unsigned long long>(few),
              static_cast<unsigned long long>(many));
  EXPECT_EQ(many, few) << "500 more frames allocated " << (many - few) << " times";
}

}  // namespace
}  // namespace edgepose::tools
