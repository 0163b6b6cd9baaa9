// SPDX-License-Identifier: Apache-2.0
// Tunnel-sequence odometry against PCL 1.13, in one process, on the same simulated sweeps:
// PCL's ICP, point-to-plane ICP, GICP and NDT chained frame to frame, and est::LidarOdometry
// (default frame-to-map, and frame-to-frame). Prints ms per sweep (median, mean, p99), ATE after
// SE(3) alignment as % of path length, and final drift, one markdown table per sequence.
//
// Usage: bench_tunnel_odometry [SWEEPS [PRESETS]]   (or env EDGEPOSE_BENCH_SWEEPS / _PRESETS)
//   SWEEPS   sweeps per sequence (default 120; 30 for a quick run)
//   PRESETS  comma list of features, mixed, each optionally NAME:SWEEPS (default "features,mixed:260")
// "mixed" starts 10 m before its 40 m smooth featureless stretch; 260 sweeps (54 m) cross it.
#include <pcl/common/io.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"
#include "edgepose/tunnel_sim/presets.hpp"
#include "edgepose/tunnel_sim/tunnel_simulator.hpp"
#include "trajectory_metrics.hpp"  // tools/edgepose: Umeyama alignment, ATE, final drift

namespace {

using edgepose::core::Point;
using edgepose::tools::Trajectory;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using CloudN = pcl::PointCloud<pcl::PointNormal>;

double env_or(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atof(v) : fallback;
}

// Inputs of every PCL method (chosen so each finishes in about a minute per 120 sweeps);
// EDGEPOSE_BENCH_<NAME> overrides each for tuning runs.
constexpr double kMinRange = 0.5, kMaxRange = 40.0;  // same crop as LidarOdometry's defaults
const float kSourceLeaf = static_cast<float>(env_or("EDGEPOSE_BENCH_SOURCE_LEAF", 0.4));  // pcl::VoxelGrid (centroids)
const float kTargetLeaf = static_cast<float>(env_or("EDGEPOSE_BENCH_TARGET_LEAF", 0.2));  // previous sweep, the target
const int kNormalK = static_cast<int>(env_or("EDGEPOSE_BENCH_NORMAL_K", 15));  // point-to-plane target normals
const double kNormalRadius = env_or("EDGEPOSE_BENCH_NORMAL_RADIUS", 0.0);       // > 0: radius search instead of k
const double kMaxCorrespondence = env_or("EDGEPOSE_BENCH_MAX_CORRESPONDENCE", 1.0);
const int kMaxIterations = static_cast<int>(env_or("EDGEPOSE_BENCH_MAX_ITERATIONS", 50));

struct Sequence {
  std::string name;
  std::vector<std::vector<Point>> sweeps;
  std::vector<std::int64_t> stamps_ns;
  Trajectory truth_start;  // lidar at each sweep's start, in the first sweep's frame
  Trajectory truth_mid;    // lidar at each sweep's middle, in the first sweep's middle frame
};

Sequence simulate(const std::string& name, int count) {
  const auto config = edgepose::tunnel_sim::preset(name);
  if (!config) {
    std::fprintf(stderr, "unknown preset '%s'\n", name.c_str());
    std::exit(2);
  }
  const edgepose::tunnel_sim::TunnelSimulator sim(*config);
  int first = 0;
  if (name == "mixed") first = sim.sweep_at_station(config->tunnel.smooth_ranges.at(0).start_m - 10.0);
  count = std::min(count, sim.sweep_count() - first);
  const double half = config->lidar.sweep_period_s / 2;
  Sequence s;
  s.name = name;
  s.sweeps.resize(static_cast<std::size_t>(count));
  const double t0 = sim.sweep_start_s(first);
  const Eigen::Isometry3d start0 = sim.T_first_lidar(t0).inverse(), mid0 = sim.T_first_lidar(t0 + half).inverse();
  for (int i = 0; i < count; ++i) {
    sim.sweep(first + i, s.sweeps[static_cast<std::size_t>(i)]);
    const double t = sim.sweep_start_s(first + i);
    s.stamps_ns.push_back(static_cast<std::int64_t>(std::llround((t - t0) * 1e9)));
    s.truth_start.push_back(start0 * sim.T_first_lidar(t));
    s.truth_mid.push_back(mid0 * sim.T_first_lidar(t + half));
  }
  return s;
}

// One method: takes a sweep, returns the lidar pose in the first sweep's frame.
struct Estimate {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  bool degenerate = false;  // ours only: degenerate_axes != 0
};
using Step = std::function<Estimate(const std::vector<Point>&, std::int64_t stamp_ns)>;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Cloud::Ptr crop_to_pcl(const std::vector<Point>& sweep) {
  Cloud::Ptr c(new Cloud);
  c->reserve(sweep.size());
  for (const Point& p : sweep) {
    const double r2 = double{p.x_m} * p.x_m + double{p.y_m} * p.y_m + double{p.z_m} * p.z_m;
    if (r2 >= kMinRange * kMinRange && r2 <= kMaxRange * kMaxRange) c->push_back(pcl::PointXYZ(p.x_m, p.y_m, p.z_m));
  }
  return c;
}

Cloud::Ptr voxel(const Cloud::Ptr& in, float leaf) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(in);
  grid.setLeafSize(leaf, leaf, leaf);
  Cloud::Ptr out(new Cloud);
  grid.filter(*out);
  return out;
}

// Frame-to-frame chaining with a constant-velocity guess, for any PCL registration type.
// prepare(sweep) -> (source, target-for-next-sweep); register(source, target, guess) -> delta.
template <typename SourceT, typename TargetT>
Step pcl_chain(std::function<std::pair<SourceT, TargetT>(const std::vector<Point>&)> prepare,
               std::function<Eigen::Matrix4f(const SourceT&, const TargetT&, const Eigen::Matrix4f&)> align) {
  struct State {
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    Eigen::Matrix4f velocity = Eigen::Matrix4f::Identity();  // T_prev_current of the last sweep
    TargetT previous{};
    bool first = true;
  };
  auto state = std::make_shared<State>();
  return [state, prepare, align](const std::vector<Point>& sweep, std::int64_t) {
    auto [source, target] = prepare(sweep);
    if (!state->first) {
      const Eigen::Matrix4f delta = align(source, state->previous, state->velocity);
      state->pose = state->pose * delta.cast<double>();
      state->velocity = delta;
    }
    state->first = false;
    state->previous = target;
    Eigen::Isometry3d T;
    T.matrix() = state->pose;
    // Keep the rotation orthonormal: products of float matrices drift off SO(3).
    const Eigen::Quaterniond q(Eigen::Matrix3d(T.linear()));
    T.linear() = q.normalized().toRotationMatrix();
    state->pose = T.matrix();
    return Estimate{T, false};
  };
}

using XyzPair = std::pair<Cloud::Ptr, Cloud::Ptr>;
std::function<XyzPair(const std::vector<Point>&)> prepare_xyz() {
  return [](const std::vector<Point>& sweep) {
    const Cloud::Ptr all = crop_to_pcl(sweep);
    return XyzPair{voxel(all, kSourceLeaf), voxel(all, kTargetLeaf)};
  };
}

using NormalPair = std::pair<CloudN::Ptr, CloudN::Ptr>;
std::function<NormalPair(const std::vector<Point>&)> prepare_normals() {
  return [](const std::vector<Point>& sweep) {
    const Cloud::Ptr all = crop_to_pcl(sweep);
    const Cloud::Ptr source = voxel(all, kSourceLeaf), target = voxel(all, kTargetLeaf);
    // Point-to-plane (TransformationEstimationPointToPlaneLLS) uses the target's normals only.
    CloudN::Ptr s(new CloudN);
    pcl::copyPointCloud(*source, *s);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(target);
    if (kNormalRadius > 0) {
      ne.setRadiusSearch(kNormalRadius);
    } else {
      ne.setKSearch(kNormalK);
    }
    pcl::PointCloud<pcl::Normal> normals;
    ne.compute(normals);
    CloudN::Ptr t(new CloudN);
    pcl::concatenateFields(*target, normals, *t);
    // Points whose neighbourhood gave no normal would poison the linear solve.
    t->erase(std::remove_if(t->begin(), t->end(), [](const pcl::PointNormal& p) { return !std::isfinite(p.normal_x); }),
             t->end());
    t->width = static_cast<std::uint32_t>(t->size());
    t->height = 1;
    return NormalPair{s, t};
  };
}

Step ours(edgepose::est::LidarOdometry::Mode mode) {
  edgepose::est::LidarOdometry::Config config;
  config.mode = mode;
  auto odometry = std::make_shared<edgepose::est::LidarOdometry>(config, edgepose::est::LidarOdometry::Capacity{});
  return [odometry](const std::vector<Point>& sweep, std::int64_t stamp_ns) {
    using namespace edgepose::core;
    PointsView view{sweep, static_cast<std::uint8_t>(kFieldXyz | kFieldIntensity | kFieldTime | kFieldRing), {}};
    view.meta.stamp.t_sample_ns = stamp_ns;
    const auto result = odometry->update(view);
    return Estimate{result.T_world_lidar, result.degenerate_axes != 0};
  };
}

struct Row {
  std::string name;
  double median_ms = 0, mean_ms = 0, p99_ms = 0, cpu_median_ms = 0;
  int degenerate = 0;
  int backward = 0;  // sweeps whose estimated step points against the true direction of travel
  edgepose::tools::TrajectoryErrors start, mid;
};

// EDGEPOSE_BENCH_METHODS: substrings of the method names to run (comma list); empty: all.
bool selected(const std::string& name) {
  const char* v = std::getenv("EDGEPOSE_BENCH_METHODS");
  if (v == nullptr || *v == '\0') return true;
  std::stringstream list(v);
  for (std::string item; std::getline(list, item, ',');) {
    if (!item.empty() && name.find(item) != std::string::npos) return true;
  }
  return false;
}

// Runs one method over the sequence and appends its row (when selected).
void run(std::vector<Row>& rows, const std::string& name, const Sequence& seq, const std::function<Step()>& make) {
  if (!selected(name)) return;
  const Step step = make();
  std::vector<double> ms, cpu;
  Trajectory estimate;
  Row r;
  for (std::size_t i = 0; i < seq.sweeps.size(); ++i) {
    const double c0 = thread_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    const Estimate e = step(seq.sweeps[i], seq.stamps_ns[i]);
    const double elapsed = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double c1 = thread_cpu_ms();
    estimate.push_back(e.T);
    r.degenerate += e.degenerate ? 1 : 0;
    if (i > 0) {  // sweep 0 registers nothing
      ms.push_back(elapsed);
      cpu.push_back(c1 - c0);
    }
  }
  for (std::size_t i = 1; i < estimate.size(); ++i) {
    const Eigen::Vector3d step_est = estimate[i].translation() - estimate[i - 1].translation();
    const Eigen::Vector3d step_true = seq.truth_start[i].translation() - seq.truth_start[i - 1].translation();
    r.backward += step_est.dot(step_true) < 0 ? 1 : 0;
  }
  // The mean as well: where sweeps differ in work (ours maps only some), the median alone
  // says how long most take, not what the board's core spends on average.
  for (const double t : ms) r.mean_ms += t / static_cast<double>(ms.size());
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  r.cpu_median_ms = cpu[cpu.size() / 2];
  r.name = name;
  r.median_ms = ms[ms.size() / 2];
  r.p99_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(ms.size()))) - 1)];
  r.start = edgepose::tools::evaluate_trajectory(estimate, seq.truth_start).value();
  r.mid = edgepose::tools::evaluate_trajectory(estimate, seq.truth_mid).value();
  std::fprintf(stderr, "  %s done (%.1f ms median)\n", name.c_str(), r.median_ms);
  rows.push_back(r);
}

void benchmark(const Sequence& seq) {
  using Mode = edgepose::est::LidarOdometry::Mode;
  std::size_t points = 0;
  for (const auto& s : seq.sweeps) points += s.size();
  double path_m = 0;
  for (std::size_t i = 1; i < seq.truth_start.size(); ++i) {
    path_m += (seq.truth_start[i].translation() - seq.truth_start[i - 1].translation()).norm();
  }
  std::printf("\n%s: %zu sweeps (VLP-16, motion distortion on), %.1f m, %zu points per sweep on average\n\n", seq.name.c_str(),
              seq.sweeps.size(), path_m, points / seq.sweeps.size());
  std::vector<Row> rows;
  run(rows, "edgepose icp-p2l frame-to-map (default)", seq, [] { return ours(Mode::frame_to_map); });
  run(rows, "edgepose icp-p2l frame-to-frame", seq, [] { return ours(Mode::frame_to_frame); });

  using Align = std::function<Eigen::Matrix4f(const Cloud::Ptr&, const Cloud::Ptr&, const Eigen::Matrix4f&)>;
  run(rows, "PCL IterativeClosestPoint", seq, [] { return pcl_chain<Cloud::Ptr, Cloud::Ptr>(prepare_xyz(), Align([](const Cloud::Ptr& s, const Cloud::Ptr& t, const Eigen::Matrix4f& guess) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setInputSource(s);
    icp.setInputTarget(t);
    icp.setMaxCorrespondenceDistance(kMaxCorrespondence);
    icp.setMaximumIterations(kMaxIterations);
    icp.setTransformationEpsilon(1e-8);
    Cloud out;
    icp.align(out, guess);
    return icp.getFinalTransformation();
  })); });
  run(rows, "PCL ICP point-to-plane", seq, [] { return pcl_chain<CloudN::Ptr, CloudN::Ptr>(prepare_normals(), [](const CloudN::Ptr& s, const CloudN::Ptr& t, const Eigen::Matrix4f& guess) {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    icp.setInputSource(s);
    icp.setInputTarget(t);
    icp.setMaxCorrespondenceDistance(kMaxCorrespondence);
    icp.setMaximumIterations(kMaxIterations);
    icp.setTransformationEpsilon(1e-8);
    CloudN out;
    icp.align(out, guess);
    return icp.getFinalTransformation();
  }); });
  run(rows, "PCL GICP", seq, [] { return pcl_chain<Cloud::Ptr, Cloud::Ptr>(prepare_xyz(), Align([](const Cloud::Ptr& s, const Cloud::Ptr& t, const Eigen::Matrix4f& guess) {
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputSource(s);
    gicp.setInputTarget(t);
    gicp.setMaxCorrespondenceDistance(kMaxCorrespondence);
    gicp.setMaximumIterations(kMaxIterations);
    gicp.setTransformationEpsilon(1e-5);
    Cloud out;
    gicp.align(out, guess);
    return gicp.getFinalTransformation();
  })); });
  run(rows, "PCL NDT", seq, [] { return pcl_chain<Cloud::Ptr, Cloud::Ptr>(prepare_xyz(), Align([](const Cloud::Ptr& s, const Cloud::Ptr& t, const Eigen::Matrix4f& guess) {
    pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
    ndt.setResolution(1.0F);
    ndt.setStepSize(0.1);
    ndt.setTransformationEpsilon(1e-3);
    ndt.setMaximumIterations(35);
    ndt.setInputSource(s);
    ndt.setInputTarget(t);
    Cloud out;
    ndt.align(out, guess);
    return ndt.getFinalTransformation();
  })); });

  double p2l_ms = 0;
  for (const Row& r : rows) {
    if (r.name == "PCL ICP point-to-plane") p2l_ms = r.median_ms;
  }
  std::printf("| method | ms median | ms mean | ms p99 | CPU ms median | ATE %% (start truth) | ATE %% (mid truth) | final drift m | PCL p2l ms / this ms | backward steps | degenerate sweeps |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (const Row& r : rows) {
    const bool ours_row = r.name.rfind("edgepose", 0) == 0;
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.3f | %.3f | %.3f | %.1fx | %d | %s |\n", r.name.c_str(), r.median_ms, r.mean_ms, r.p99_ms, r.cpu_median_ms,
                100.0 * r.start.ate_rmse_aligned_m / r.start.path_length_m, 100.0 * r.mid.ate_rmse_aligned_m / r.mid.path_length_m,
                r.start.final_drift_m, p2l_ms > 0 ? p2l_ms / r.median_ms : 0.0, r.backward,
                ours_row ? std::to_string(r.degenerate).c_str() : "-");
  }
  std::fflush(stdout);
}

std::string arg_or_env(int argc, char** argv, int index, const char* env, const char* fallback) {
  if (argc > index) return argv[index];
  if (const char* v = std::getenv(env)) return v;
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int sweeps = std::max(3, std::atoi(arg_or_env(argc, argv, 1, "EDGEPOSE_BENCH_SWEEPS", "120").c_str()));
  std::stringstream presets(arg_or_env(argc, argv, 2, "EDGEPOSE_BENCH_PRESETS", "features,mixed:260"));
  std::printf("tunnel odometry vs PCL 1.13, one thread. PCL inputs: range crop %.1f-%.1f m, pcl::VoxelGrid source %.2f m,\n"
              "target (previous sweep) %.2f m, max correspondence %.1f m, %d iterations max, constant-velocity guess;\n"
              "point-to-plane normals k=%d on the target; NDT 1.0 m cells, step 0.1. Timed per sweep: conversion,\n"
              "crop, downsampling, normals / covariances, trees and registration (ours: update()); wall time,\n"
              "and the thread's CPU time (less sensitive to a shared machine's load).\n",
              kMinRange, kMaxRange, kSourceLeaf, kTargetLeaf, kMaxCorrespondence, kMaxIterations, kNormalK);
  for (std::string item; std::getline(presets, item, ',');) {
    if (item.empty()) continue;
    const std::size_t colon = item.find(':');
    const std::string name = item.substr(0, colon);
    const int count = colon == std::string::npos ? sweeps : std::max(3, std::atoi(item.c_str() + colon + 1));
    std::fprintf(stderr, "simulating %s...\n", name.c_str());
    benchmark(simulate(name, count));
  }
  return 0;
}
