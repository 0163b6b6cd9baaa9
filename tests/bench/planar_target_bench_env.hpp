// SPDX-License-Identifier: Apache-2.0
/// Benchmark experiments: EDGEPOSE_BENCH_SET="key=value,..." overrides a locator Config field.
#pragma once

#include <cstdlib>
#include <string>

#include "edgepose/est/planar_target/planar_target.hpp"

namespace {

// Experiments: EDGEPOSE_BENCH_SET="threshold=20,tilt_views=4,..." overrides the locator's config.
inline void apply_env(edgepose::est::planar_target::PlanarTargetLocator::Config& c) {
  const char* env = std::getenv("EDGEPOSE_BENCH_SET");
  if (!env) return;
  std::string s(env);
  std::size_t at = 0;
  while (at < s.size()) {
    std::size_t end = s.find(',', at);
    if (end == std::string::npos) end = s.size();
    const std::string kv = s.substr(at, end - at);
    const std::size_t eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    const double v = eq == std::string::npos ? 0.0 : std::atof(kv.c_str() + eq + 1);
    if (k == "threshold") c.fast_hessian.threshold = static_cast<float>(v);
    else if (k == "init_sample") c.fast_hessian.init_sample_px = static_cast<int>(v);
    else if (k == "levels") c.template_levels = static_cast<int>(v);
    else if (k == "scale_step") c.template_scale_step = static_cast<float>(v);
    else if (k == "pad") c.template_pad_px = static_cast<int>(v);
    else if (k == "tilt_views") c.template_tilt_views = static_cast<int>(v);
    else if (k == "tilt") c.template_tilt = static_cast<float>(v);
    else if (k == "tilt_kp") c.template_tilt_max_keypoints = static_cast<int>(v);
    else if (k == "min_inliers") c.min_inliers = static_cast<int>(v);
    else if (k == "max_kp") c.fast_hessian.max_keypoints = static_cast<int>(v);
    else if (k == "ratio") c.match.ratio = static_cast<float>(v);
    else if (k == "max_bits") c.match.max_distance_bits = static_cast<int>(v);
    else if (k == "fine") c.fine_upsample = v != 0.0;
    else if (k == "max_sigma_r") c.max_rotation_sigma_deg = v;
    else if (k == "fine_max") c.fine_max_px = static_cast<int>(v);
    else if (k == "dense") c.dense.enabled = v != 0.0;
    else if (k == "dense_iter") c.dense.iterations = static_cast<int>(v);
    else if (k == "dense_coarse") c.dense.coarse_iterations = static_cast<int>(v);
    else if (k == "dense_points") c.dense.max_points = static_cast<int>(v);
    else if (k == "dense_grid") c.dense_grid = static_cast<int>(v);
    else if (k == "dense_huber") c.dense.huber_k = v;
    else if (k == "dense_shift_px") c.dense.max_corner_shift_px = v;
    else if (k == "dense_shift_rel") c.dense.max_corner_shift_rel = v;
    else if (k == "dense_wide_zncc") c.dense.wide_min_zncc = v;
    else if (k == "fine_min_inliers") c.fine_min_inliers = static_cast<int>(v);
    at = end + 1;
  }
}

}  // namespace
