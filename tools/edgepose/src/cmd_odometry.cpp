// SPDX-License-Identifier: Apache-2.0
// edgepose odometry: lidar odometry over a recorded sequence, one KITTI pose line per sweep.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/est/lidar_odometry/lidar_odometry.hpp"
#include "backend_registry.hpp"
#include "edgepose/hal/lidar/pcap_scan_source.hpp"
#include "edgepose/hal/replay/file_scan_source.hpp"
#include "json_line.hpp"
#include "odometry_config.hpp"
#include "trajectory_metrics.hpp"

namespace edgepose::tools {

namespace {

constexpr const char* kUsage =
    "usage: edgepose odometry --input PATH [--format kitti|pcd|ply|pcap] [--lidar vlp16|hdl32e|os1 --meta M.json]\n"
    "                         [--method icp-p2p|icp-p2l|ndt|gicp] [--mode f2f|map] [--config odometry.yaml]\n"
    "                         [--prior PRIOR.txt] --output poses.txt [--json]\n\n"
    "Runs lidar odometry over a sequence (a folder of sweeps, or a KITTI sequence folder with velodyne/\n"
    "and times.txt) and writes one KITTI pose line per sweep (row-major 3x4, the first identity).\n"
    "Prints frames, median and p99 ms per sweep and the degenerate-frame count at the end (with --json\n"
    "as one JSON object on stdout's last line). Options override the config file.\n"
    "--prior: an external motion estimate (a flight controller's IMU / flow odometry) as KITTI poses,\n"
    "one line per sweep; the motion between its lines replaces the constant-velocity prediction and\n"
    "is what the estimate keeps along degenerate directions (tunnel-sim writes one as prior.txt).";

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

void progress(std::size_t done, std::size_t total, double ms) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? static_cast<int>(kWidth * done / total) : 0;
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu sweeps, %.2f ms", filled, "##############################", kWidth - filled, "",
               done, total, ms);
}

}  // namespace

int cmd_odometry(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help"}, {"--input", "--format", "--method", "--mode", "--config", "--output", "--lidar", "--meta", "--prior"});
  if (args.flag("--help")) {
    std::puts(kUsage);
    return kExitOk;
  }
  auto usage_error = [](const std::string& what) {
    std::fprintf(stderr, "edgepose odometry: %s\n", what.c_str());
    return kExitUsage;
  };
  if (!args.error().empty()) return usage_error(args.error());
  if (!args.option("--input") || !args.option("--output")) return usage_error("--input PATH and --output FILE are required");

  est::LidarOdometry::Config config;
  if (auto c = args.option("--config")) {
    if (auto ok = load_odometry_config(*c, config); !ok) return usage_error(std::string(ok.error().message()));
  }
  if (auto m = args.option("--method")) {
    auto method = est::parse_icp_method(*m);
    if (!method) return usage_error("--method: expected icp-p2p, icp-p2l, ndt or gicp, got '" + *m + "'");
    config.icp.method = *method;
  }
  if (auto m = args.option("--mode")) {
    if (*m != "f2f" && *m != "map") return usage_error("--mode: expected f2f or map, got '" + *m + "'");
    config.mode = *m == "f2f" ? est::LidarOdometry::Mode::frame_to_frame : est::LidarOdometry::Mode::frame_to_map;
  }

  Trajectory prior;
  if (auto p = args.option("--prior")) {
    auto read = read_kitti_poses(*p);
    if (!read) return usage_error(std::string(read.error().message()));
    prior = std::move(*read);
  }

  const std::string input = *args.option("--input");
  const bool pcap = args.option("--format") == "pcap" || input.ends_with(".pcap");
  std::unique_ptr<hal::ScanSource> source;
  std::size_t total = 0;  // sweeps to expect, for the progress bar (0: unknown)
  constexpr std::size_t kMaxPoints = 131072;
  if (pcap) {
    const std::string lidar = args.option("--lidar").value_or("vlp16");
    if (lidar != "vlp16" && lidar != "hdl32e" && lidar != "os1") return usage_error("--lidar: expected vlp16, hdl32e or os1, got '" + lidar + "'");
    if (lidar == "os1" && !args.option("--meta")) return usage_error("--lidar os1 needs --meta SENSOR.json");
    hal::lidar::PcapScanSource::Config pcap_config;
    pcap_config.decoder = lidar_decoder(lidar, args.option("--meta").value_or(""));
    pcap_config.path = input;
    pcap_config.max_points = kMaxPoints;
    source = std::make_unique<hal::lidar::PcapScanSource>(std::move(pcap_config));
  } else {
    hal::replay::FileScanSource::Config file_config;
    file_config.path = input;
    if (std::filesystem::is_directory(file_config.path + "/velodyne")) file_config.path += "/velodyne";  // KITTI layout
    if (auto f = args.option("--format")) {
      file_config.format = hal::replay::parse_cloud_format(*f);
      if (!file_config.format) return usage_error("--format: expected kitti, pcd, ply or pcap, got '" + *f + "'");
    }
    file_config.max_points = kMaxPoints;
    auto files = std::make_unique<hal::replay::FileScanSource>(std::move(file_config));
    if (auto ok = files->configure(); !ok) return usage_error(std::string(ok.error().message()));
    total = files->file_count();
    source = std::move(files);
  }
  if (source->state() == hal::LifecycleState::unconfigured) {
    if (auto ok = source->configure(); !ok) return usage_error(std::string(ok.error().message()));
  }

  std::FILE* out = std::fopen(args.option("--output")->c_str(), "w");
  if (out == nullptr) return usage_error(*args.option("--output") + ": cannot create");

  est::LidarOdometry odometry(config, {kMaxPoints, est::LidarOdometry::Capacity{}.max_map_voxels});
  std::vector<double> ms;
  std::size_t degenerate = 0;
  const bool tty = isatty(STDERR_FILENO) != 0;
  (void)source->start();
  for (;;) {
    auto scan = source->acquire(std::int64_t{1} * 1'000'000'000);
    if (!scan) {
      if (scan.error().code == core::Errc::end_of_stream) break;
      std::fclose(out);
      if (tty) std::fputc('\n', stderr);
      return usage_error(std::string(scan.error().message()));
    }
    const std::size_t sweep = ms.size();
    if (!prior.empty() && sweep >= prior.size()) {
      std::fclose(out);
      return usage_error("--prior: " + std::to_string(prior.size()) + " poses, but the input has more sweeps");
    }
    std::optional<est::LidarOdometry::Prior> motion;
    if (!prior.empty() && sweep > 0) motion = est::LidarOdometry::Prior{prior[sweep - 1].inverse() * prior[sweep]};
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = odometry.update(scan->view, motion);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    (void)source->release(*scan);
    if (result.status == core::PoseStatus::degenerate) ++degenerate;
    const Eigen::Matrix4d T = result.T_world_lidar.matrix();
    std::fprintf(out, "%.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e\n", T(0, 0), T(0, 1), T(0, 2), T(0, 3),
                 T(1, 0), T(1, 1), T(1, 2), T(1, 3), T(2, 0), T(2, 1), T(2, 2), T(2, 3));
    if (tty) progress(ms.size(), total, ms.back());
  }
  std::fclose(out);
  if (tty) std::fputc('\n', stderr);
  const double median = percentile(ms, 0.5);
  const double p99 = percentile(ms, 0.99);
  if (args.flag("--json")) {
    JsonLine j;
    j.add("frames", static_cast<std::uint64_t>(ms.size())).add("ms_median", median).add("ms_p99", p99)
        .add("degenerate_frames", static_cast<std::uint64_t>(degenerate));
    std::puts(j.str().c_str());
  } else {
    std::printf("frames %zu, median %.2f ms, p99 %.2f ms per sweep, %zu degenerate frames\n", ms.size(), median, p99, degenerate);
  }
  return kExitOk;
}

}  // namespace edgepose::tools
