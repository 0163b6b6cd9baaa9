// SPDX-License-Identifier: Apache-2.0
// K.yaml reader: OpenCV FileStorage, exceptions translated to Errors here.
#include "edgepose/est/planar_target/camera_intrinsics.hpp"

#include <sys/stat.h>

namespace edgepose::est::planar_target {

namespace {
constexpr const char* kWhere = "camera_yaml";
}

core::Result<CameraIntrinsics> read_camera_intrinsics(const char* path) {
  struct stat st {};
  if (::stat(path, &st) != 0) {
    return core::fail(core::make_sys_error(core::Errc::not_found, errno, kWhere, "%s: cannot open intrinsics file", path));
  }
  CameraIntrinsics cam;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: not an OpenCV FileStorage file", path));
    }
    cv::Mat K;
    fs["camera_matrix"] >> K;
    if (K.rows != 3 || K.cols != 3) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: camera_matrix missing or not 3x3", path));
    }
    K.convertTo(K, CV_64F);
    cam.K = cv::Matx33d(K);
    cv::Mat d;
    fs["distortion_coefficients"] >> d;
    if (!d.empty()) {
      if (d.total() < 4 || (d.rows != 1 && d.cols != 1)) {
        return core::fail(core::make_error(core::Errc::corrupt_data, kWhere,
                                           "%s: distortion_coefficients must be a vector of 4, 5, 8, 12 or 14", path));
      }
      d.reshape(1, 1).convertTo(cam.distortion, CV_64F);
    }
    fs["image_width"] >> cam.width;
    fs["image_height"] >> cam.height;
  } catch (const cv::Exception& e) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: %s", path, e.msg.c_str()));
  }
  if (cam.K(0, 0) <= 0.0 || cam.K(1, 1) <= 0.0) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: camera_matrix focal lengths must be > 0", path));
  }
  if (cam.width <= 0 || cam.height <= 0) {
    return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: image_width and image_height must be > 0", path));
  }
  return cam;
}

}  // namespace edgepose::est::planar_target
