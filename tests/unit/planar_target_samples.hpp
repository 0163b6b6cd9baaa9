// SPDX-License-Identifier: Apache-2.0
/// OpenCV's sample images for the planar-target tests, fetched once into the build tree.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace edgepose::test {

/// The folder holding graf1.png, graf3.png, H1to3p.xml, baboon.jpg, box.png, box_in_scene.png, fetched by
/// tests/data/fetch_opencv_samples.sh on first use; empty when that failed (tests then skip loudly).
inline std::string opencv_samples_dir() {
  static const std::string dir = [] {
    const std::string d = EDGEPOSE_OPENCV_SAMPLES_DIR;
    const std::string cmd = "sh '" EDGEPOSE_SOURCE_DIR "/tests/data/fetch_opencv_samples.sh' '" + d + "'";
    return std::system(cmd.c_str()) == 0 ? d : std::string();
  }();
  return dir;
}

}  // namespace edgepose::test
