// SPDX-License-Identifier: Apache-2.0
// A rendered data set on disk and its labels reader (docs/binpick-sim.md, "Files").
#include "edgepose/binpick_sim/dataset.hpp"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "edgepose/tunnel_sim/hash_random.hpp"

namespace edgepose::binpick_sim {

namespace {

constexpr const char* kWhere = "binpick_sim";

std::string image_name(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "img_%04zu.png", i);
  return name;
}

// PNG of an RGB image. allocation boundary: cv::Mat header over our bytes, imwrite's encoder.
bool write_png(const std::string& path, const RgbImage& img) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  try {
    return cv::imwrite(path, bgr, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception&) {
    return false;
  }
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
  return s.substr(b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string item; std::getline(in, item, ',');) f.push_back(trim(item));
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

}  // namespace

core::Status write_camera_yaml(const std::string& path, const CameraModel& c) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot write %s", path.c_str()));
    fs << "image_width" << c.width << "image_height" << c.height;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1));
    fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 5, 1>(c.k1, c.k2, 0, 0, 0));
  } catch (const cv::Exception&) {
    return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot write %s", path.c_str()));
  }
  return {};
}

core::Status write_dataset(const std::string& dir, const SceneConfig& scene, const std::vector<BlockPose>& poses,
                           std::uint64_t seed, unsigned jobs, bool with_empty_image) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot create %s: %s", dir.c_str(), ec.message().c_str()));

  // Images, in parallel: image i depends only on (scene, pose i, hash(seed, i)).
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const std::size_t total = poses.size() + (with_empty_image ? 1 : 0);
  const BlockRenderer renderer(scene);
  auto worker = [&]() {
    for (std::size_t i = next++; i < total && !failed; i = next++) {
      const BlockPose* pose = i < poses.size() ? &poses[i] : nullptr;
      const std::string name = pose ? image_name(i) : std::string("empty.png");
      const RgbImage img = renderer.render(pose, tunnel_sim::hash_keys(seed, i));
      if (!write_png(dir + "/" + name, img)) failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 1; j < std::max(1U, jobs); ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failed) return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot write an image in %s", dir.c_str()));

  std::ofstream labels(dir + "/labels.csv");
  std::ofstream T(dir + "/poses.csv");
  labels << "image,X,Y,Z,U,V,W\n";
  T << "image,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23,T30,T31,T32,T33\n";
  const Eigen::Isometry3d T_cam_stage = camera_from_stage(scene.camera_height_mm);
  char line[512];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const BlockPose& p = poses[i];
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", image_name(i).c_str(), p.x_mm, p.y_mm,
                  p.z_mm, p.u_deg, p.v_deg, p.w_deg);
    labels << line;
    Eigen::Matrix4d M = (T_cam_stage * stage_from_block(p)).matrix();
    M.block<3, 1>(0, 3) /= 1000.0;  // metres
    T << image_name(i);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        std::snprintf(line, sizeof line, ",%.17g", M(r, c));
        T << line;
      }
    }
    T << "\n";
  }
  labels.close();
  T.close();
  if (!labels || !T) return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot write labels.csv/poses.csv in %s", dir.c_str()));
  EDGEPOSE_TRY(write_camera_yaml(dir + "/K.yaml", scene.camera));

  // cell.yaml: what a model-based estimator or a checker needs besides K.
  try {
    cv::FileStorage fs(dir + "/cell.yaml", cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw cv::Exception();
    Eigen::Matrix4d M = T_cam_stage.matrix();
    M.block<3, 1>(0, 3) /= 1000.0;
    cv::Mat Tcs(4, 4, CV_64F);
    for (int r = 0; r < 4; ++r) for (int c = 0; c < 4; ++c) Tcs.at<double>(r, c) = M(r, c);
    fs << "camera_height_mm" << scene.camera_height_mm;
    fs << "T_cam_stage_m" << Tcs;
    fs << "block_size_mm" << cv::Mat(cv::Vec3d(scene.block.length_mm, scene.block.width_mm, scene.block.thickness_mm));
    fs << "seed" << static_cast<double>(seed);
    fs << "noise_sigma_dn" << scene.noise_sigma_dn << "defocus_sigma_px" << scene.defocus_sigma_px
       << "motion_blur_px" << scene.motion_blur_px << "supersample" << scene.supersample;
  } catch (const cv::Exception&) {
    return core::fail(core::make_error(core::Errc::io_error, kWhere, "cannot write %s/cell.yaml", dir.c_str()));
  }
  return {};
}

core::Result<std::vector<LabelRow>> parse_labels(const std::string& text, const char* source) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) header = split(line);
  }
  if (header.empty()) return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s: empty file (want a header image,X,Y,Z,U,V,W)", source));
  static constexpr const char* kColumns[7] = {"image", "X", "Y", "Z", "U", "V", "W"};
  std::size_t col[7];
  for (int k = 0; k < 7; ++k) {
    std::size_t found = header.size();
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == kColumns[k]) found = c;
    }
    if (found == header.size()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %d: no column '%s' (want image,X,Y,Z,U,V,W)", source, line_no, kColumns[k]));
    }
    col[k] = found;
  }
  std::vector<LabelRow> rows;
  std::map<std::string, int> seen;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != header.size()) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %d: %zu fields, the header has %zu", source, line_no, f.size(), header.size()));
    }
    LabelRow row;
    row.image = f[col[0]];
    if (row.image.empty()) return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %d: empty image name", source, line_no));
    if (const auto [it, fresh] = seen.emplace(row.image, line_no); !fresh) {
      return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %d: image %s repeats line %d", source, line_no, row.image.c_str(), it->second));
    }
    double* out[6] = {&row.pose.x_mm, &row.pose.y_mm, &row.pose.z_mm, &row.pose.u_deg, &row.pose.v_deg, &row.pose.w_deg};
    for (int k = 1; k < 7; ++k) {
      const std::string& s = f[col[k]];
      const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), *out[k - 1]);
      if (err != std::errc() || end != s.data() + s.size() || !std::isfinite(*out[k - 1])) {
        return core::fail(core::make_error(core::Errc::corrupt_data, kWhere, "%s line %d, column %zu (%s): '%s' is not a finite number", source, line_no, col[k] + 1, kColumns[k], s.c_str()));
      }
    }
    rows.push_back(row);
  }
  if (rows.empty()) return core::fail(core::make_error(core::Errc::truncated, kWhere, "%s: a header but no rows", source));
  return rows;
}

}  // namespace edgepose::binpick_sim
