// SPDX-License-Identifier: Apache-2.0
/// A rendered data set on disk (images, labels.csv, poses.csv, K.yaml, cell.yaml) and the
/// labels reader the trainer uses (docs/binpick-sim.md, "Files").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "edgepose/binpick_sim/block_renderer.hpp"
#include "edgepose/core/result.hpp"

namespace edgepose::binpick_sim {

/// Writes `dir`/img_NNNN.png for each pose (NNNN from `first_index`), labels.csv, poses.csv,
/// K.yaml and cell.yaml. Image i uses noise seed hash(seed, i). `jobs` threads render in
/// parallel (the bytes do not depend on it). Errors: io_error (cannot create or write).
core::Status write_dataset(const std::string& dir, const SceneConfig& scene, const std::vector<BlockPose>& poses,
                           std::uint64_t seed, unsigned jobs = 1, bool with_empty_image = false);

/// Writes K.yaml (OpenCV FileStorage: camera_matrix, distortion_coefficients, image_width,
/// image_height). Errors: io_error.
core::Status write_camera_yaml(const std::string& path, const CameraModel& camera);

/// One row of labels.csv.
struct LabelRow {
  std::string image;  ///< file name, relative to the labels file's folder
  BlockPose pose;
};

/// Parses labels.csv text: header `image,X,Y,Z,U,V,W` (these columns, any order, others
/// ignored), then one row per image. `source` names the file in errors (1-based line, column).
/// Errors: corrupt_data (bad header, ragged row, not a finite number, repeated image),
/// truncated (no rows).
core::Result<std::vector<LabelRow>> parse_labels(const std::string& text, const char* source);

}  // namespace edgepose::binpick_sim
