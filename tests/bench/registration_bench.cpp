// SPDX-License-Identifier: Apache-2.0
// Registration against PCL 1.13 on the same sweeps, in one process: the real outdoor lidar
// pair (reference transform from its source), same downsampled input, same start (identity).
// Prints ms per alignment (median of repeats, one core) and the error from the reference.
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <vector>

#include "edgepose/est/registration/icp.hpp"
#include "edgepose/est/registration/scan_normals.hpp"
#include "edgepose/est/registration/voxel_grid.hpp"
#include "test_files.hpp"

namespace {

using edgepose::est::IcpConfig;
using edgepose::est::IcpMethod;
constexpr int kRepeats = 5;

struct Outcome {
  double ms = 0;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
};

Outcome time_it(const std::function<Eigen::Matrix4d()>& run) {
  std::vector<double> ms;
  Outcome o;
  for (int i = 0; i < kRepeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    o.T = run();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  o.ms = ms[ms.size() / 2];
  return o;
}

void report(const char* name, const Outcome& o, const Eigen::Matrix4d& reference) {
  const Eigen::Matrix4d e = reference.inverse() * o.T;
  const double deg = Eigen::AngleAxisd(Eigen::Matrix3d(e.block<3, 3>(0, 0))).angle() * 180.0 / 3.14159265358979;
  std::printf("%-28s %9.2f ms  %7.3f m  %6.3f deg\n", name, o.ms, e.block<3, 1>(0, 3).norm(), deg);
}

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const std::vector<Eigen::Vector3d>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return c;
}

pcl::PointCloud<pcl::PointNormal>::Ptr with_normals(const pcl::PointCloud<pcl::PointXYZ>::Ptr& c) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  pcl::PointCloud<pcl::Normal> normals;
  ne.setInputCloud(c);
  ne.setKSearch(15);
  ne.compute(normals);
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  pcl::concatenateFields(*c, normals, *out);
  return out;
}

}  // namespace

int main() {
  using namespace edgepose;
  auto load = [](const char* f) {
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : test::load_cloud(test::shared_data(std::string("lidar_pair_outdoor/") + f))) v.emplace_back(p.x_m, p.y_m, p.z_m);
    return v;
  };
  const auto target_all = load("251370668.pcd");
  const auto source_all = load("251371071.pcd");
  Eigen::Matrix4d reference;
  std::ifstream in(test::shared_data("lidar_pair_outdoor/relative.txt"));
  for (int i = 0; i < 16; ++i) in >> reference(i / 4, i % 4);

  est::VoxelGrid grid(200000);
  std::vector<Eigen::Vector3d> target, source;
  target.reserve(200000);
  source.reserve(200000);
  grid.downsample(target_all, 0.25, target);
  grid.downsample(source_all, 0.5, source);
  std::printf("outdoor pair: target %zu points (0.25 m), source %zu points (0.5 m), %d repeats, median\n\n", target.size(),
              source.size(), kRepeats);
  std::printf("%-28s %12s %9s %10s\n", "method", "time", "error", "rotation");

  // Per-point normals (as the odometry fits them), inside the timed part: PCL's point-to-plane
  // row below excludes its normal estimation, so this is the harder comparison.
  est::ScanNormals target_fit({}, target.size());
  est::ScanNormals source_fit({}, source.size());
  std::vector<Eigen::Vector3f> target_normals, source_normals;
  target_normals.reserve(target.size());
  source_normals.reserve(source.size());
  for (IcpMethod method : {IcpMethod::point_to_point, IcpMethod::point_to_plane, IcpMethod::gicp, IcpMethod::ndt}) {
    // Configured once, as a board does: its memory is not part of a registration's time.
    est::VoxelMap map({method == IcpMethod::ndt ? 1.0 : 0.5, 20, 200}, 20000);
    const Outcome o = time_it([&] {
      map.clear();
      target_fit.compute(target, target_normals);
      map.add(target, target_normals);
      if (method == IcpMethod::gicp) source_fit.compute(source, source_normals);
      const std::span<const Eigen::Vector3f> own = method == IcpMethod::gicp ? std::span<const Eigen::Vector3f>(source_normals)
                                                                             : std::span<const Eigen::Vector3f>();
      IcpConfig cfg;
      cfg.method = method;
      cfg.max_iterations = 100;
      cfg.degeneracy_threshold = 0;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (double d : {2.0, 1.0, 0.5}) T = est::align(source, map, T, d, d / 3, cfg, own).T_map_source;
      return T.matrix();
    });
    report((std::string("edgepose ") + std::string(est::to_string(method))).c_str(), o, reference);
  }

  const auto pt = to_pcl(target);
  const auto ps = to_pcl(source);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  report("PCL IterativeClosestPoint", time_it([&] {
           pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
           icp.setInputSource(ps);
           icp.setInputTarget(pt);
           icp.setMaxCorrespondenceDistance(1.0);
           icp.setMaximumIterations(100);
           icp.align(aligned);
           return icp.getFinalTransformation().cast<double>().eval();
         }),
         reference);
  const auto nt = with_normals(pt);
  const auto ns = with_normals(ps);
  pcl::PointCloud<pcl::PointNormal> aligned_n;
  report("PCL ICP point-to-plane", time_it([&] {
           pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
           icp.setInputSource(ns);
           icp.setInputTarget(nt);
           icp.setMaxCorrespondenceDistance(1.0);
           icp.setMaximumIterations(100);
           icp.align(aligned_n);
           return icp.getFinalTransformation().cast<double>().eval();
         }),
         reference);
  report("PCL GICP", time_it([&] {
           pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
           gicp.setInputSource(ps);
           gicp.setInputTarget(pt);
           gicp.setMaxCorrespondenceDistance(1.0);
           gicp.setMaximumIterations(100);
           gicp.align(aligned);
           return gicp.getFinalTransformation().cast<double>().eval();
         }),
         reference);
  report("PCL NDT (1.0 m, step 0.1)", time_it([&] {
           pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
           ndt.setResolution(1.0);
           ndt.setStepSize(0.1);
           ndt.setTransformationEpsilon(0.01);
           ndt.setMaximumIterations(35);
           ndt.setInputSource(ps);
           ndt.setInputTarget(pt);
           ndt.align(aligned);
           return ndt.getFinalTransformation().cast<double>().eval();
         }),
         reference);
  std::printf("\n(PCL point-to-plane time excludes its normal estimation.)\n");
  return 0;
}
