// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/pose_file_sink.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;
using core::make_sys_error;

namespace {
constexpr std::size_t kIoBufferBytes = 64 * 1024;
}  // namespace

PoseFileSink::~PoseFileSink() {
  if (file_ != nullptr) std::fclose(file_);
}

core::Status PoseFileSink::on_configure() {
  if (config_.path.empty()) return fail(make_error(Errc::invalid_config, "pose_file", "path is empty"));
  if (file_ != nullptr) std::fclose(file_);
  file_ = std::fopen(config_.path.c_str(), "w");
  if (file_ == nullptr) {
    return fail(make_sys_error(Errc::io_error, errno, "pose_file", "%s: cannot create", config_.path.c_str()));
  }
  io_buffer_ = std::make_unique<char[]>(kIoBufferBytes);
  std::setvbuf(file_, io_buffer_.get(), _IOFBF, kIoBufferBytes);
  if (config_.format == Format::csv) {
    std::fputs("sequence,t_capture_ns,latency_ns,status,quality,parent,child,x_m,y_m,z_m,qw,qx,qy,qz,"
               "var_x,var_y,var_z,var_rx,var_ry,var_rz,degenerate_axes\n",
               file_);
  }
  return {};
}

void PoseFileSink::on_stop() noexcept {
  if (file_ != nullptr) std::fflush(file_);
}

core::Status PoseFileSink::on_publish(const core::PoseMsg& pose) noexcept {
  const Eigen::Matrix4d T = pose.T_parent_child.matrix();
  int written = 0;
  if (config_.format == Format::kitti) {
    if (!pose.usable()) {
      ++stats_.dropped;  // KITTI rows carry no status: a stale or missing pose is not written
      return {};
    }
    written = std::fprintf(file_, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", T(0, 0), T(0, 1),
                           T(0, 2), T(0, 3), T(1, 0), T(1, 1), T(1, 2), T(1, 3), T(2, 0), T(2, 1), T(2, 2), T(2, 3));
  } else {
    // Several short snprintf calls into a stack line: glibc's printf allocates a scratch
    // buffer for formats with many conversions (tests/alloc caught it).
    const Eigen::Quaterniond q(pose.T_parent_child.rotation());
    const auto& c = pose.covariance;
    const std::string_view parent = pose.parent.view();
    const std::string_view child = pose.child.view();
    char line[512];
    std::size_t used = 0;
    auto append = [&](int n) { used = n < 0 ? sizeof line : std::min(sizeof line, used + static_cast<std::size_t>(n)); };
    append(std::snprintf(line, sizeof line, "%llu,%lld,%lld,%s,%.4f,", static_cast<unsigned long long>(pose.sequence),
                         static_cast<long long>(pose.t_capture_ns), static_cast<long long>(pose.latency_ns),
                         core::to_string(pose.status).data(), static_cast<double>(pose.quality)));
    append(std::snprintf(line + used, sizeof line - used, "%.*s,%.*s,", static_cast<int>(parent.size()), parent.data(),
                         static_cast<int>(child.size()), child.data()));
    append(std::snprintf(line + used, sizeof line - used, "%.9g,%.9g,%.9g,", T(0, 3), T(1, 3), T(2, 3)));
    append(std::snprintf(line + used, sizeof line - used, "%.9g,%.9g,%.9g,%.9g,", q.w(), q.x(), q.y(), q.z()));
    append(std::snprintf(line + used, sizeof line - used, "%.6g,%.6g,%.6g,", c(0, 0), c(1, 1), c(2, 2)));
    append(std::snprintf(line + used, sizeof line - used, "%.6g,%.6g,%.6g,%u\n", c(3, 3), c(4, 4), c(5, 5),
                         unsigned{pose.degenerate_axes}));
    written = std::fputs(line, file_);
  }
  if (written < 0 || (config_.flush_each && std::fflush(file_) != 0)) {
    ++stats_.failed;
    return fail(make_sys_error(Errc::io_error, errno, "pose_file", "%s: write failed", config_.path.c_str()));
  }
  ++stats_.published;
  return {};
}

}  // namespace edgepose::hal::replay
