// SPDX-License-Identifier: Apache-2.0
#include "odometry_config.hpp"

#include <filesystem>

#include "yaml_fields.hpp"

namespace edgepose::tools {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

Eigen::Vector3d vector3(const YAML::Node& n, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!n) return fallback;
  if (!n.IsSequence() || n.size() != 3) Fields::fail_at(key, "expected [x, y, z] in metres, got " + shown(n));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!YAML::convert<double>::decode(n[i], v(i))) Fields::fail_at(key, "expected numbers, got " + shown(n[i]));
  }
  return v;
}

void parse(const YAML::Node& root, est::LidarOdometry::Config& c) {
  Fields f(root, "");
  const std::string mode = f.one_of("mode", {"f2f", "map"}, false, c.mode == est::LidarOdometry::Mode::frame_to_frame ? "f2f" : "map");
  c.mode = mode == "f2f" ? est::LidarOdometry::Mode::frame_to_frame : est::LidarOdometry::Mode::frame_to_map;
  const std::string method = f.one_of("method", {"icp-p2p", "icp-p2l", "ndt", "gicp"}, false, std::string(est::to_string(c.icp.method)));
  c.icp.method = *est::parse_icp_method(method);
  const std::string kernel = f.one_of("kernel", {"none", "huber", "cauchy", "geman_mcclure"}, false,
                                      std::string(est::to_string(c.icp.kernel)));
  c.icp.kernel = *est::parse_robust_kernel(kernel);
  c.icp.max_iterations = static_cast<int>(f.count("max_iterations", 1, 1000, static_cast<std::size_t>(c.icp.max_iterations)));
  c.icp.convergence_step = f.number("convergence_step", 1e-9, 1, c.icp.convergence_step);
  c.icp.degeneracy_threshold = f.number("degeneracy_threshold", 0, 10, c.icp.degeneracy_threshold);
  c.icp.probe_below = f.number("probe_below", 0, 10, c.icp.probe_below);
  c.icp.probe_step_m = f.number("probe_step_m", 0.01, 10, c.icp.probe_step_m);
  c.icp.probe_threshold = f.number("probe_threshold", 0, 10, c.icp.probe_threshold);
  c.icp.probe_release = f.number("probe_release", 1, 100, c.icp.probe_release);
  c.prior_degeneracy_threshold = f.number("prior_degeneracy_threshold", 0, 10, c.prior_degeneracy_threshold);
  c.prior_gate_constraint = f.number("prior_gate_constraint", 0, 10, c.prior_gate_constraint);
  c.prior_gate_m = f.number("prior_gate_m", 0, 100, c.prior_gate_m);
  c.icp.damping = f.number("damping", 0, 1e6, c.icp.damping);
  c.min_range_m = f.number("min_range_m", 0, 1000, c.min_range_m);
  c.max_range_m = f.number("max_range_m", 0.1, 10000, c.max_range_m);
  c.self_box_min_m = vector3(f.get("self_box_min_m", false), "self_box_min_m", c.self_box_min_m);
  c.self_box_max_m = vector3(f.get("self_box_max_m", false), "self_box_max_m", c.self_box_max_m);
  c.voxel_m = f.number("voxel_m", 0.01, 100, c.voxel_m);
  c.max_points_per_voxel = static_cast<int>(f.count("max_points_per_voxel", 1, 1000, static_cast<std::size_t>(c.max_points_per_voxel)));
  c.normal_radius_m = f.number("normal_radius_m", 0, 100, c.normal_radius_m);
  c.kernel_scale_m = f.number("kernel_scale_m", 0, 10, c.kernel_scale_m);
  c.normals.radius_per_range = f.number("normal_radius_per_range", 0, 1, c.normals.radius_per_range);
  c.normals.min_radius_m = f.number("normal_min_radius_m", 0.01, 10, c.normals.min_radius_m);
  c.normals.max_radius_m = f.number("normal_max_radius_m", 0.01, 10, c.normals.max_radius_m);
  c.normals.min_incidence_cos = f.number("normal_min_incidence_cos", 0, 1, c.normals.min_incidence_cos);
  c.icp.normal_agreement_cos = f.number("normal_agreement_cos", 0, 1, c.icp.normal_agreement_cos);
  c.map_sample_m = f.number("map_sample_m", 0.005, 100, c.map_sample_m);
  c.scan_sample_m = f.number("scan_sample_m", 0.005, 100, c.scan_sample_m);
  c.map_every_m = f.number("map_every_m", 0, 100, c.map_every_m);
  c.map_every_rad = f.number("map_every_rad", 0, 3.2, c.map_every_rad);
  c.map_radius_m = f.number("map_radius_m", 1, 10000, c.map_radius_m);
  c.map_spacing_m = f.number("map_spacing_m", 0, 100, c.map_spacing_m);
  c.outlier_radius_m = f.number("outlier_radius_m", 0, 10, c.outlier_radius_m);
  c.outlier_min_neighbours = static_cast<int>(f.count("outlier_min_neighbours", 0, 1000, static_cast<std::size_t>(c.outlier_min_neighbours)));
  c.deskew = f.boolean("deskew", c.deskew);
  c.max_speed_m_s = f.number("max_speed_m_s", 0.01, 1000, c.max_speed_m_s);
  c.max_rate_rad_s = f.number("max_rate_rad_s", 0.01, 100, c.max_rate_rad_s);
  c.sweep_period_s = f.number("sweep_period_s", 0.001, 10, c.sweep_period_s);
  const std::string spin = f.one_of("spin", {"clockwise", "counter_clockwise"}, false,
                                    c.spin == est::SpinDirection::clockwise ? "clockwise" : "counter_clockwise");
  c.spin = spin == "clockwise" ? est::SpinDirection::clockwise : est::SpinDirection::counter_clockwise;
  c.threshold.initial_threshold_m = f.number("initial_threshold_m", 0.01, 100, c.threshold.initial_threshold_m);
  c.threshold.min_motion_m = f.number("min_motion_m", 0, 10, c.threshold.min_motion_m);
  c.threshold.max_threshold_m = f.number("max_threshold_m", 0.01, 100, c.threshold.max_threshold_m);
  f.reject_unknown();
  if (c.min_range_m >= c.max_range_m) Fields::fail_at("min_range_m", "must be below max_range_m");
}

}  // namespace

core::Status load_odometry_config(const std::string& path, est::LidarOdometry::Config& config) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return fail(make_error(Errc::not_found, "odometry_config", "%s: no such config file", path.c_str()));
  }
  try {
    parse(YAML::LoadFile(path), config);
  } catch (const SchemaError& e) {
    return fail(make_error(Errc::invalid_config, "odometry_config", "%s: %s", path.c_str(), e.what()));
  } catch (const YAML::Exception& e) {
    return fail(make_error(Errc::corrupt_data, "odometry_config", "%s: line %d: %s", path.c_str(), e.mark.line + 1, e.msg.c_str()));
  }
  return {};
}

}  // namespace edgepose::tools
