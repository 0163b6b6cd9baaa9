// SPDX-License-Identifier: Apache-2.0
// A same-grey-different-colour target: coloured shapes whose BT.601 luma is all equal, so a grey
// detector sees a flat image. With the Gaussian colour model's channels (ColourModel::geusebroek_e)
// the target is learnt and its pose recovered from a rendered view (pose set here, not computed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "edgepose/est/planar_target/planar_target.hpp"
#include "planar_target_equal_grey.hpp"

namespace pt = edgepose::est::planar_target;


TEST(PlanarTargetColour, EqualGreyTargetNeedsTheColourModel) {
  const cv::Mat target = edgepose::test::equal_grey_target(7);
  cv::Mat grey;
  cv::cvtColor(target, grey, cv::COLOR_BGR2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey, &lo, &hi);
  ASSERT_LE(hi - lo, 2.0) << "the test target is not equal-grey";  // the premise

  pt::PlanarTargetLocator::Config grey_config;
  pt::PlanarTargetLocator grey_locator(grey_config, {});
  auto grey_result = grey_locator.configure_template(target);
  EXPECT_FALSE(grey_result.has_value()) << "a grey detector should find too few features";

  pt::PlanarTargetLocator::Config colour_config;
  colour_config.preprocess.colour = pt::ColourModel::geusebroek_e;
  colour_config.tracking = false;
  pt::PlanarTargetLocator locator(colour_config, {});
  ASSERT_TRUE(locator.configure_template(target).has_value());
  pt::CameraIntrinsics cam;
  cam.K = cv::Matx33d(900, 0, 640, 0, 900, 360, 0, 0, 1);
  cam.width = 1280;
  cam.height = 720;
  ASSERT_TRUE(locator.configure_target(0.64, 0.48, cam).has_value());  // 1 mm per template pixel

  // 1.3 m ahead, tilted 25 deg about (1, 0.5, 0), rolled 15 deg: image = K [r1 r2 t] S target.
  Eigen::Matrix3d R = (Eigen::AngleAxisd(15.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(25.0 * M_PI / 180.0, Eigen::Vector3d(1, 0.5, 0).normalized())).toRotationMatrix();
  const Eigen::Vector3d t(0.05, -0.03, 1.3);
  const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  const cv::Matx33d S(0.001, 0, -0.32, 0, 0.001, -0.24, 0, 0, 1);
  cv::Mat view(720, 1280, CV_8UC3, cv::Scalar(120, 120, 120));
  cv::warpPerspective(target, view, cam.K * Rt * S, view.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  auto r = locator.locate(view);
  ASSERT_TRUE(r.has_value()) << r.error().message();
  ASSERT_TRUE(r->found) << "matches " << r->homography.matches << ", inliers " << r->homography.inliers;
  const double dt = (r->T_cam_target.topRightCorner<3, 1>() - t).norm() / t.norm();
  const double dr = Eigen::AngleAxisd(Eigen::Matrix3d(r->T_cam_target.topLeftCorner<3, 3>().transpose() * R)).angle() * 180.0 / M_PI;
  std::printf("equal-grey target, colour model: %d template keypoints, %d inliers, t err %.2f %% of range, R err %.2f deg\n",
              locator.template_keypoints(), r->homography.inliers, 100.0 * dt, dr);
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 1.0);

  // The same view as a HAL rgb8 frame (channel order swapped) gives the same pose.
  cv::Mat rgb;
  cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
  edgepose::core::ImageView frame;
  frame.data = reinterpret_cast<const std::byte*>(rgb.data);
  frame.width = 1280;
  frame.height = 720;
  frame.stride_bytes = static_cast<std::uint32_t>(rgb.step);
  frame.format = edgepose::core::PixelFormat::rgb8;
  auto r2 = locator.locate(frame);
  ASSERT_TRUE(r2 && r2->found);
  EXPECT_LT((r2->T_cam_target - r->T_cam_target).norm(), 1e-3);
}
