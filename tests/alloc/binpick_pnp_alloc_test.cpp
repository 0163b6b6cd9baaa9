// SPDX-License-Identifier: Apache-2.0
// Fixed memory in the block-pose code written here: after construction, BlockEdges::refine (edge
// search, two-edge model, line fits, corners), the symmetry canonicalisation, the base frame, the Epson numbers
// and the PoseMsg allocate nothing. The whole locate() also runs OpenCV (resize, Otsu,
// findContours, IPPE, LM, projectPoints), which allocates inside: that count is printed and
// expected non-zero, which also shows the counter sees this pipeline.
#include <gtest/gtest.h>

#include <cstdio>

#include "alloc_counter.hpp"
#include "binpick_pnp_scene.hpp"
#include "edgepose/est/bin_picking/block_edges.hpp"
#include "edgepose/est/bin_picking/block_pose.hpp"
#include "edgepose/est/bin_picking/block_pose_frames.hpp"

namespace bp = edgepose::est::binpick;
using namespace edgepose::test::binpick_pnp;

namespace edgepose::test {
namespace {

TEST(BinpickPnpAlloc, EdgesAndFramesAllocateNothingAfterConstruction) {
  const auto cam = basler_camera();
  const Eigen::Matrix4d truth = camera_over_floor(0.7, 0.05) * make_T(0.01, 0.0, 0.0, 0.4, 0.0, 0.0);
  const cv::Mat img = render(cam, {truth}, Shading{}, 1);
  bp::BlockEdges edges({}, cam.width, cam.height);
  bp::TopFace face;
  ASSERT_TRUE(edges.segment(img, face).value());
  const auto approx = face.corners_px;
  ASSERT_TRUE(edges.refine(img, approx, 0.0, face));
  bp::BlockPoseEstimator est({}, cam);
  auto pose = est.locate(img);
  ASSERT_TRUE(pose && pose->found);
  const Eigen::Matrix4d T_base_cam = make_T(0.4, 0.0, 0.8, 0.3, 3.0, 0.0);
  {
    AllocationScope scope;
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE(edges.refine(img, approx, 0.0, face));
      ASSERT_TRUE(edges.refine(img, face.corners_px, 3.0, face));
      const std::array<double, 4> side_face_px = {0.0, 0.0, 2.0, 1.0};  // the two-edge model's path
      ASSERT_TRUE(edges.refine(img, face.corners_px, 3.0, face, &side_face_px));
      Eigen::Matrix<double, 6, 6> cov = pose->covariance;
      const Eigen::Matrix4d c = bp::canonical_block_pose(pose->T_parent_block, &cov);
      const bp::BlockPose base = bp::to_base_frame(*pose, T_base_cam);
      const auto n = bp::to_xyzuvw_mm_deg(base.T_parent_block);
      const core::PoseMsg msg = bp::to_pose_msg(base, "base", static_cast<std::uint64_t>(i), 0);
      ASSERT_TRUE(msg.usable() && std::isfinite(n[3]) && c.allFinite());
    }
    EXPECT_EQ(scope.counted().total(), 0U) << "news " << scope.counted().news << ", mallocs " << scope.counted().mallocs;
  }
  AllocationScope scope(false);
  auto again = est.locate(img);
  ASSERT_TRUE(again && again->found);
  std::printf("one locate(): %llu allocations, at the marked OpenCV boundaries (segmentation, PnP)\n",
              static_cast<unsigned long long>(scope.counted().total()));
  EXPECT_GT(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
