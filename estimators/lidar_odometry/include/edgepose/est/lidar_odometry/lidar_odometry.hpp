// SPDX-License-Identifier: Apache-2.0
/// LidarOdometry: the pose of a spinning lidar (a drone in a tunnel) in the frame of its first
/// sweep, from each sweep alone: crop, deskew, downsample, register to a local voxel map (or the
/// previous sweep), detect degenerate directions and hold the prediction along them.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "edgepose/core/pose.hpp"
#include "edgepose/core/views.hpp"
#include "edgepose/est/lidar_odometry/adaptive_threshold.hpp"
#include "edgepose/est/lidar_odometry/deskew.hpp"
#include "edgepose/est/registration/icp.hpp"
#include "edgepose/est/registration/scan_normals.hpp"
#include "edgepose/est/registration/voxel_grid.hpp"
#include "edgepose/est/registration/voxel_map.hpp"

namespace edgepose::est {

class LidarOdometry {
 public:
  enum class Mode : std::uint8_t {
    frame_to_frame,  ///< register each sweep to the previous one (the seed paper's method)
    frame_to_map,    ///< register to a local voxel map of recent sweeps (default)
  };

  struct Config {
    Mode mode = Mode::frame_to_map;
    /// No normal agreement test: on the simulated roadways it changed nothing measurable
    /// (six mixed seeds 0.142 % either way, features 0.018 %) and fitting the registration
    /// sample's normals for it was a third of all work (docs/lidar-odometry.md). Converged at
    /// a 0.5 mm step, not 0.1: when half the sweeps registered twice (before the deskew inside
    /// the registration) both registrations took 7 Gauss-Newton steps on average, the last
    /// ones creeping along the roadway's axis. 4.4 % fewer instructions, accuracy unchanged
    /// (six mixed seeds 0.027 %).
    /// Degenerate below 0.0005 of the constraint matrix, and where the probe of the cost
    /// (constraint_probe.hpp) finds less than 0.001 in a direction that scores below 0.015
    /// there (docs/lidar-odometry.md, "The probe"): the featureless box's axis scores 0.002-0.013
    /// in the matrix from normal-fit noise, the mixed roadway's smooth stretch 0.008-0.02 from
    /// far steel sets; probed, 0.0000-0.0002 against 0.002-0.015. 0.03 probed the stretch too:
    /// mixed 4.8 ms per sweep against 2.9, for the same box results.
    IcpConfig icp{.convergence_step = 5e-4, .degeneracy_threshold = 0.0005, .probe_below = 0.015, .normal_agreement_cos = 0.0};
    double min_range_m = 0.5;     ///< closer returns are the drone itself or rotor wash
    double max_range_m = 40.0;
    /// Box around the sensor to drop (the airframe), in the lidar frame; empty when min >= max.
    Eigen::Vector3d self_box_min_m = Eigen::Vector3d(-0.3, -0.3, -0.3);
    Eigen::Vector3d self_box_max_m = Eigen::Vector3d(0.3, 0.3, 0.3);
    /// Map voxel: the unit of the nearest-neighbour search, of the points kept (one per
    /// map_sample_m cell of a wall fills it) and of NDT's cells. 0.5 m x 25 points searches 4x
    /// fewer points per query than 1 m x 100 and scored better (docs/lidar-odometry.md).
    double voxel_m = 0.5;
    int max_points_per_voxel = 25;
    double normal_radius_m = 0.0;  ///< NDT cells' fit radius (0: voxel_m)
    double map_spacing_m = 0.15;   ///< map points closer than this to a kept one are not added
    ScanNormals::Config normals;   ///< each map point's normal, from its own sweep
    /// With an external Prior, directions whose constraint scores below this keep the prior
    /// (icp.degeneracy_threshold applies without one: a constant-velocity guess is worth less
    /// than a weak registration). Featureless box: 0.002-0.012 along the axis, mixed roadway's
    /// smooth stretch 0.01-0.03 (docs/lidar-odometry.md). 0.008 since the 0.6 m registration
    /// sample, whose far points lift the box's axis: on four box seeds 0.005 left 44 of 800
    /// sweeps unflagged and 6 backward steps, 0.008 left 17 and 5; six mixed seeds 0.025 %
    /// either way.
    double prior_degeneracy_threshold = 0.008;
    /// The prior's innovation gate: along a direction scoring below prior_gate_constraint,
    /// the registration may move the sensor at most prior_gate_m from the prior's prediction;
    /// beyond it the pose is moved back to the gate and the direction reported degenerate.
    /// Set it to about 2 sigma of the prior's per-sweep position error (the simulated flight
    /// controller's: 1 cm per axis). Larger moves there are slides on a constraint that is not
    /// there (the featureless box's grazing floor normals ahead: 0.1-0.6 m in a sweep, seed 9),
    /// not corrections. Clamped, not reset to the prior: a hard hold also stopped the
    /// registration from correcting the prior's own drift on the mixed roadway. 0.06 / 0.02 m
    /// since the 0.15 m map sample, which lifts the box's axis above 0.03; at 0.03 / 0.03 m
    /// 15 sweeps of box seed 9 scored 2.9 % against the prior's 1.67 % (docs/lidar-odometry.md).
    /// Without a prior the same bar holds the start-up (LidarOdometry::gate with a gate of 0),
    /// once a registration has found a degenerate direction: along a translation scoring below
    /// it that no trusted motion has measured yet, the pose keeps the constant-velocity guess
    /// and the direction is reported degenerate. The featureless box's axis and height score
    /// 0.001-0.1 on a young map, from floor normals tilted by the estimate's own noise; left
    /// free they stepped back on 14 of 18 seeds (52 steps), held 3 times on 24 seeds (all
    /// seed 37's; twice since the release rule, LidarOdometry::update), where 0.03 or 0.045
    /// left 39 or 7 on six of them (docs/lidar-odometry.md, "The start-up hold").
    double prior_gate_constraint = 0.06;
    double prior_gate_m = 0.02;
    double kernel_scale_m = 0.0;   ///< robust kernel width; 0: a third of the correspondence threshold (KISS-ICP)
    /// A sweep is thinned to one point per cell of this size for the map: as fine as the map
    /// keeps its points (map_spacing_m). 0.1 m cost 18 % more instructions for the same scores
    /// (six mixed seeds 0.028 % against 0.027 %; docs/lidar-odometry.md).
    double map_sample_m = 0.15;
    /// And to this for registration: KISS-ICP's 1.5 alpha with alpha = max range / 100 (Vizzo
    /// et al. 2023, Sec. III-B). Against 0.3 m: six mixed seeds 0.142 -> 0.028 % (far structure
    /// weighs more evenly against the near walls), features 0.018 -> 0.022 %, 18 % fewer
    /// instructions; the featureless box without a prior is flagged less (docs/lidar-odometry.md).
    double scan_sample_m = 0.6;
    double map_radius_m = 40.0;    ///< map voxels beyond this from the sensor are evicted
    /// A sweep goes into the map once the sensor has moved this far, or turned this much,
    /// since the last one that did (0: every sweep; frame-to-frame maps every sweep). At the
    /// simulated drone's 2 m/s every second sweep: a seventh less time per sweep, the same
    /// scores (six mixed seeds 0.027 % against 0.026 %; docs/lidar-odometry.md).
    double map_every_m = 0.4;
    double map_every_rad = 5.0 * 3.14159265358979323846 / 180.0;
    double outlier_radius_m = 0.0; ///< > 0: drop points with fewer than outlier_min_neighbours within
    int outlier_min_neighbours = 2;
    bool deskew = true;
    /// Physical limits of the vehicle: a registration implying more is rejected (status lost),
    /// which stops a constant-velocity prediction from running away after a bad sweep.
    double max_speed_m_s = 10.0;
    double max_rate_rad_s = 3.0;
    double sweep_period_s = 0.1;   ///< for time-from-azimuth when a sweep carries no point times
    SpinDirection spin = SpinDirection::clockwise;
    AdaptiveThreshold::Config threshold;
  };

  /// Sizes fixed at construction (from the board file's capacities).
  struct Capacity {
    std::size_t max_points = 131072;  ///< points per sweep; more are dropped and counted
    std::size_t max_map_voxels = 30000;  ///< x max_points_per_voxel x 28 bytes of map (a float point, normal and range each)
  };

  /// An external motion prior for the next sweep (IMU / attitude integration): the motion of
  /// the sensor since the previous sweep. Replaces the constant-velocity prediction.
  struct Prior {
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  };

  struct Result {
    Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();  ///< world = first sweep's lidar frame
    bool converged = false;
    int iterations = 0;
    std::size_t points_in = 0;        ///< of the sweep
    std::size_t points_used = 0;      ///< registered (after crop and downsampling)
    std::size_t points_dropped = 0;   ///< beyond capacity (sweep or map)
    bool mapped = false;              ///< the sweep went into the map (Config::map_every_m)
    std::size_t correspondences = 0;
    double rmse_m = 0;
    double threshold_m = 0;           ///< correspondence distance used
    std::uint8_t degenerate_axes = 0; ///< PoseMsg bits [tx ty tz rx ry rz], lidar frame
    Degeneracy degeneracy;            ///< of the registration's constraint matrix, weak translations probed
    Matrix6d H = Matrix6d::Zero();
    Matrix6d covariance = Matrix6d::Zero();  ///< rmse^2 H^-1 on constrained directions; 1e6 on degenerate ones
    core::PoseStatus status = core::PoseStatus::ok;
  };

  LidarOdometry(const Config& config, const Capacity& capacity);

  /// Processes one sweep. The first sweep defines the world frame (identity pose).
  /// Never allocates after construction.
  Result update(const core::PointsView& sweep, const std::optional<Prior>& prior = std::nullopt) noexcept;

  /// The result as a PoseMsg (parent "odom", child "lidar").
  static core::PoseMsg to_pose(const Result& result, const core::FrameMeta& meta, std::uint64_t sequence) noexcept;

  void reset() noexcept;
  const VoxelMap& map() const noexcept { return map_; }

 private:
  /// Scratch that lives as long as the estimator; the hot path only clear()s it.
  struct Workspace {
    std::vector<Eigen::Vector3d> raw_points;   // cropped, as measured
    std::vector<float> raw_times;              // as the sweep gives them; unset without a time field
    bool times_from_azimuth = false;           // the sweep had none: prepare() derives them
    std::vector<Eigen::Vector3d> first_points; // the first sweep, kept until a velocity is known
    std::vector<float> first_times;
    std::vector<std::int32_t> sample_index;    // the map sample as indices into the cropped sweep
    std::vector<Eigen::Vector3d> sample_raw;   // the map sample as measured
    std::vector<float> sample_times;
    std::vector<Eigen::Vector3d> map_points;   // the map sample deskewed, offered to the map
    std::vector<Eigen::Vector3d> icp_points;   // the registration sample
    std::vector<float> icp_times;              // their times, for the deskew inside the registration
    std::vector<Eigen::Vector3d> world_points; // the map points the map accepts, world frame
    std::vector<Eigen::Vector3f> normals;      // of world_points, world frame; zero: none
    std::vector<float> ranges;                 // of world_points
    std::vector<std::int32_t> icp_index;       // icp_points as indices into the map sample
    std::vector<Eigen::Vector3f> icp_normals;  // their normals, sensor frame, where a test uses them (else empty)
  };
  std::size_t crop(const core::PointsView& sweep) noexcept;
  /// Samples `points` for the map and for registration, deskews the samples with the twist
  /// and fits their normals.
  std::size_t prepare(std::span<const Eigen::Vector3d> points, std::span<const float> times_s,
                      const Vector6d& twist_per_s) noexcept;
  /// Deskews the map sample again with a better twist.
  void redeskew(const Vector6d& twist_per_s) noexcept;
  void gather_icp_points() noexcept;
  /// Deskews the registration sample, as measured, with `twist_per_s`.
  void deskew_icp_points(const Vector6d& twist_per_s) noexcept;
  /// Whether two twists move the sweep's end apart by more than the tolerances.
  bool differs(const Vector6d& a, const Vector6d& b, double tolerance_m, double tolerance_rad) const noexcept;

  /// Deskews the registration sample again inside the registration whenever the motion
  /// the estimate implies has moved away from the one it was deskewed with.
  class IcpDeskew final : public SourceUpdate {
   public:
    explicit IcpDeskew(LidarOdometry& odometry) noexcept : odometry_(odometry) {}
    bool update(const Eigen::Isometry3d& T_map_source) noexcept override;

   private:
    LidarOdometry& odometry_;
  };
  std::size_t add_to_map(const Eigen::Isometry3d& pose) noexcept;
  IcpResult register_sweep(const Eigen::Isometry3d& initial, double threshold_m, double degeneracy_threshold) noexcept;
  /// Along translations the registration constrains below Config::prior_gate_constraint,
  /// moves the registered pose back to within gate_m of the prediction and reports them
  /// degenerate where it moved it: the external prior's innovation gate (prior_gate_m), and
  /// without a prior, once seen_degenerate_, the start-up hold (gate 0, only along
  /// translations no trusted motion has measured yet, measured_).
  /// Returns what it held: the world translations it moved the pose back along.
  struct Held {
    std::array<Eigen::Vector3d, 6> directions{};
    std::size_t count = 0;
    std::span<const Eigen::Vector3d> all() const noexcept { return {directions.data(), count}; }
  };
  Held gate(IcpResult& icp, const Eigen::Isometry3d& predicted, double gate_m, bool unmeasured_only) const noexcept;
  /// Takes a clearly measured motion (`delta`, registered with constraint `d`) as the trusted
  /// one along the translations it constrains by kTrustedConstraint; elsewhere the trusted
  /// translation stays the one measured last where they were.
  void trust(const Eigen::Isometry3d& delta, const Degeneracy& d) noexcept;

  Config config_;
  Capacity capacity_;
  Workspace ws_;
  VoxelGrid grid_;
  ScanNormals normals_;
  NearestCache nearest_;  // registration scratch: searches reused between iterations
  VoxelMap map_;
  AdaptiveThreshold threshold_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_delta_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_mapped_ = Eigen::Isometry3d::Identity();  // the pose of the last sweep mapped
  std::int64_t last_stamp_ns_ = 0;
  double dt_s_ = 0.1;                      // since the last sweep, for the one being registered
  Vector6d map_twist_ = Vector6d::Zero();  // the twist the map sample is deskewed with
  Vector6d icp_twist_ = Vector6d::Zero();  // the twist the registration sample is deskewed with
  IcpDeskew icp_deskew_{*this};
  bool first_ = true;
  bool second_ = false;
  Eigen::Vector3d held_direction_ = Eigen::Vector3d::Zero();  // of the last sweep's probe (IcpConfig)
  // The motion a held direction keeps (trust()), from runs of kTrustedRun sweeps on which
  // every direction was clearly constrained (clearly_constrained()); clear_run_ counts them.
  Eigen::Isometry3d trusted_delta_ = Eigen::Isometry3d::Identity();
  int clear_run_ = 0;
  // The world translations along which trust() has taken a motion: the sum of u u^T.
  Eigen::Matrix3d measured_ = Eigen::Matrix3d::Zero();
  // Whether a registration has found a degenerate direction: from then on, without a prior,
  // gate() holds the weak translations not yet measured (where the scene has shown that it
  // can fail to constrain, a weak constraint may be one that is not there).
  bool seen_degenerate_ = false;
  Held start_up_held_;  // by the last sweep's gate()
};

}  // namespace edgepose::est
