// SPDX-License-Identifier: Apache-2.0
#include "scan_estimator.hpp"

#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"
#include "edgepose/est/scan_centroid.hpp"
#include "odometry_config.hpp"

namespace edgepose::tools {

namespace {

class CentroidEstimator final : public ScanEstimator {
 public:
  explicit CentroidEstimator(std::size_t min_points) : estimator_({min_points, 200.0f}) {}
  core::PoseMsg update(const core::PointsView& scan, std::uint64_t sequence) noexcept override {
    return est::ScanCentroid::to_pose(estimator_.update(scan), scan.meta, sequence);
  }

 private:
  est::ScanCentroid estimator_;
};

class OdometryEstimator final : public ScanEstimator {
 public:
  OdometryEstimator(const est::LidarOdometry::Config& config, const est::LidarOdometry::Capacity& capacity)
      : odometry_(config, capacity) {}
  core::PoseMsg update(const core::PointsView& scan, std::uint64_t sequence) noexcept override {
    return est::LidarOdometry::to_pose(odometry_.update(scan), scan.meta, sequence);
  }

 private:
  est::LidarOdometry odometry_;
};

}  // namespace

core::Result<std::unique_ptr<ScanEstimator>> make_scan_estimator(const Board& board) {
  if (board.estimator.kind == "scan-centroid") {
    return std::make_unique<CentroidEstimator>(board.estimator.min_points);
  }
  est::LidarOdometry::Config config;
  if (!board.estimator.config.empty()) EDGEPOSE_TRY(load_odometry_config(board.estimator.config, config));
  return std::make_unique<OdometryEstimator>(config, est::LidarOdometry::Capacity{board.capacities.max_points,
                                                                                  board.capacities.max_map_voxels});
}

}  // namespace edgepose::tools
