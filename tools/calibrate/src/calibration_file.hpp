// SPDX-License-Identifier: Apache-2.0
/// Opens a calibration YAML (K.yaml, HE.yaml) for writing, stamped with the time as OpenCV's
/// calibration sample stamps its files. Private to tools/calibrate.
#pragma once

#include <cerrno>
#include <ctime>
#include <opencv2/core.hpp>

#include "edgepose/core/result.hpp"

namespace edgepose::calib {

inline core::Status open_calibration_file(const char* path, const char* where, cv::FileStorage& fs) {
  fs.open(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) return core::fail(core::make_sys_error(core::Errc::io_error, errno, where, "%s: cannot create file", path));
  char when[64] = "";
  const std::time_t now = std::time(nullptr);
  std::tm tm_now{};
  if (localtime_r(&now, &tm_now) != nullptr) std::strftime(when, sizeof when, "%c", &tm_now);
  fs << "calibration_time" << when;
  return {};
}

}  // namespace edgepose::calib
