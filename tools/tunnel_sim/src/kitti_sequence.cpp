// SPDX-License-Identifier: Apache-2.0
#include "edgepose/tunnel_sim/kitti_sequence.hpp"

#include "edgepose/tunnel_sim/motion_prior.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

namespace edgepose::tunnel_sim {

namespace {
constexpr const char* kWhere = "write_kitti_sequence";

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

core::Result<File> open_for_write(const std::string& path) {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) return core::fail(core::make_sys_error(core::Errc::io_error, errno, kWhere, "%s: cannot create", path.c_str()));
  return f;
}

/// Flushes and closes, so a full disk surfaces here rather than being lost in fclose.
core::Status finish(File f, const std::string& path) {
  const bool ok = std::ferror(f.get()) == 0 && std::fflush(f.get()) == 0;
  const int err = errno;
  if (std::fclose(f.release()) != 0 || !ok) {
    return core::fail(core::make_sys_error(core::Errc::io_error, err, kWhere, "%s: write failed", path.c_str()));
  }
  return {};
}
/// One KITTI pose line: the row-major 3x4 of T.
void write_pose_line(std::FILE* f, const Eigen::Isometry3d& T) {
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) std::fprintf(f, c + r == 0 ? "%.9e" : " %.9e", M(r, c));
  }
  std::fputc('\n', f);
}
}  // namespace

core::Status write_kitti_sequence(const SimConfig& config, const std::string& dir, int sweeps) {
  const TunnelSimulator sim(config);
  if (sweeps == kWholeFlight) sweeps = sim.sweep_count() == INT_MAX ? 0 : sim.sweep_count();
  if (sweeps <= 0) {
    return core::fail(core::make_error(core::Errc::invalid_argument, kWhere,
                                       "sweeps must be positive (or kWholeFlight with a moving trajectory)"));
  }
  const std::string velodyne = dir + "/velodyne";
  std::error_code ec;
  std::filesystem::create_directories(velodyne, ec);
  if (ec) return core::fail(core::make_sys_error(core::Errc::io_error, ec.value(), kWhere, "%s: cannot create", velodyne.c_str()));

  auto poses = open_for_write(dir + "/poses.txt");
  if (!poses) return core::fail(poses.error());
  auto times = open_for_write(dir + "/times.txt");
  if (!times) return core::fail(times.error());
  auto prior = open_for_write(dir + "/prior.txt");
  if (!prior) return core::fail(prior.error());
  Eigen::Isometry3d prior_pose = Eigen::Isometry3d::Identity();

  std::vector<core::Point> points;
  std::vector<float> packed;
  char name[32];
  for (int i = 0; i < sweeps; ++i) {
    const SweepStats stats = sim.sweep(i, points);
    packed.clear();
    for (const core::Point& p : points) packed.insert(packed.end(), {p.x_m, p.y_m, p.z_m, p.intensity});
    std::snprintf(name, sizeof name, "/%06d.bin", i);
    const std::string path = velodyne + name;
    auto bin = open_for_write(path);
    if (!bin) return core::fail(bin.error());
    std::fwrite(packed.data(), sizeof(float), packed.size(), bin->get());
    EDGEPOSE_TRY(finish(std::move(*bin), path));

    write_pose_line(poses->get(), sim.ground_truth(i));
    prior_pose = prior_pose * prior_delta(sim, i, MotionPriorConfig{});
    write_pose_line(prior->get(), prior_pose);
    std::fprintf(times->get(), "%.6e\n", stats.t_start_s);
  }
  EDGEPOSE_TRY(finish(std::move(*poses), dir + "/poses.txt"));
  EDGEPOSE_TRY(finish(std::move(*prior), dir + "/prior.txt"));
  return finish(std::move(*times), dir + "/times.txt");
}

}  // namespace edgepose::tunnel_sim
