// Sub-maps of the DP-SLAM trajectory: the bottom level's output to the IEKF sub-map estimator and
// the topological graph (DESIGN.md's hierarchy). The trajectory is cut into segments by distance
// travelled, rotation or scan count; when a segment is frozen, the poses of its scans are taken
// from the CURRENT best particle (its ancestry may differ from the particle that was best while the
// segment was driven: DP-SLAM's lineages compete until the segment ends), its scans are inserted
// into a local log-odds grid expressed in the segment's start frame, and the spread of the particle
// cloud gives a covariance of the end pose relative to the start.
//
// Consecutive sub-maps share their boundary scan: the last scan of sub-map k is the first of
// sub-map k+1, and sub-map k+1 starts exactly at sub-map k's frozen end pose. Its own poses are the
// best particle's poses re-anchored at that boundary (start ⊕ Between(best[first], best[i])), so
// the relative pose of a sub-map always comes from one lineage, and the chain of sub-maps is
// continuous even when the best lineage switched between two cuts.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/geometry/stamped_pose2d.h"
#include "sar_slam/core/grid/grid_options.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace sar_slam::core {

struct SubmapOptions {
  /// A segment ends once the odometry has travelled this far since its start, metres.
  double max_distance = 5.0;
  /// ... or turned this much (sum of |heading changes| of the odometry), radians. pi/2: a corridor
  /// corner ends a sub-map, so that a local grid holds at most one turn, where the odometry's
  /// rotation noise (and so the grid's internal error) grows fastest.
  double max_rotation = 1.5707963267948966;
  /// ... or holds this many scans, both boundary scans included (a robot standing still).
  int max_scans = 100;
  /// The local grid of each sub-map (cell size, log-odds, thresholds). Its default differs from
  /// GridOptions' in one value: hits beyond 15 m (DpSlamOptions::max_usable_range) only clear free
  /// space, so a long-range laser (SICK, 80 m) does not make every sub-map grid 160 m wide.
  GridOptions grid = DefaultGrid();

  static GridOptions DefaultGrid();

  static const OptionSchema<SubmapOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

/// One frozen segment of the trajectory.
struct Submap {
  std::uint32_t id = 0;  ///< 0, 1, 2, ... in the order the sub-maps were cut
  /// base_link in the map frame at the first and last scan of the segment.
  StampedPose2D start;
  StampedPose2D end;
  /// The pose at every scan of the segment, map frame, first = start, last = end.
  Trajectory2D trajectory;
  /// Covariance (x, y, theta) of the end pose in the start frame; see CloudCovarianceInFrame.
  Eigen::Matrix3d relative_covariance = Eigen::Matrix3d::Zero();
  /// The segment's scans in a log-odds grid; the map's origin is in the START frame (the grid's
  /// frame is the start pose, so cell (c, r) lies at start ⊕ (origin + (c + 0.5, r + 0.5) res)).
  MapData grid;

  /// Between(start, end).
  Pose2D relative() const;
};

/// The weighted covariance of the particles' poses expressed in `frame` (each pose p becomes
/// Between(frame, p)), about their weighted mean (headings averaged as angle differences to the
/// first particle's, so the mean does not wrap). Weights need not be normalised; they must not
/// all be zero. A simple stand-in for the covariance of the end relative to the start: it ignores
/// the spread of the start itself (the particles' start poses are not kept by the filter's API).
/// @return a symmetric positive semi-definite matrix; zero for an empty cloud or one particle.
Eigen::Matrix3d CloudCovarianceInFrame(const std::vector<WeightedPose>& cloud, const Pose2D& frame);

/// A sub-map whose poses are frozen but whose grid is not built yet: what Cut does on the filter's
/// time is Freeze (cheap), the grid (BuildSubmapGrid: every scan of the segment into a log-odds
/// grid) may be built on another thread.
struct FrozenSubmap {
  Submap submap;  ///< everything but the grid
  struct Scan {
    LaserScan scan;
    Pose2D laser_in_start;  ///< the laser's pose in the sub-map's start frame
  };
  std::vector<Scan> scans;
  GridOptions grid;
};

/// The frozen sub-map with its grid.
Submap BuildSubmapGrid(const FrozenSubmap& frozen);

/// Cuts the trajectory of a particle filter into sub-maps. Feed it every scan right after the
/// filter processed it; it decides from the odometry when a segment is complete.
class SubmapCutter {
 public:
  /// The first sub-map gets id `first_id` and each next one the next number (a cutter started
  /// again after a reset goes on with the ids, so the levels above never see one twice).
  /// @throws std::invalid_argument when options.Validate() fails.
  explicit SubmapCutter(const SubmapOptions& options, std::uint32_t first_id = 0);

  /// Records the scan the filter just processed (the filter's scans_processed() must now be one
  /// more than before). @return true when the segment reached a limit: call Cut next.
  bool Push(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount);

  /// Freezes the current segment with the filter's current best trajectory (one pose per scan
  /// pushed so far) and particle cloud, and starts the next segment at its last scan.
  /// @throws std::invalid_argument when best_trajectory does not hold one pose per scan pushed, or
  ///         the segment has fewer than two scans.
  Submap Cut(const Trajectory2D& best_trajectory, const std::vector<WeightedPose>& particles);
  /// Cut without the grid: BuildSubmapGrid(Freeze(...)) is Cut(...). Same preconditions.
  FrozenSubmap Freeze(const Trajectory2D& best_trajectory, const std::vector<WeightedPose>& particles);

  const SubmapOptions& options() const { return options_; }
  /// Scans pushed in total, and in the current segment (its first scan included).
  std::size_t scans_pushed() const { return scans_pushed_; }
  std::size_t segment_scans() const { return segment_.size(); }
  /// Odometry distance (m) and rotation (rad) of the current segment so far.
  double segment_distance() const { return distance_; }
  double segment_rotation() const { return rotation_; }
  /// The id the next sub-map will get.
  std::uint32_t next_id() const { return next_id_; }

 private:
  struct SegmentScan {
    LaserScan scan;
    Pose2D mount;
  };

  SubmapOptions options_;
  std::vector<SegmentScan> segment_;
  std::size_t scans_pushed_ = 0;
  std::size_t first_index_ = 0;  // index in the whole trajectory of the segment's first scan
  std::optional<Pose2D> last_odom_;
  double distance_ = 0.0;
  double rotation_ = 0.0;
  std::optional<Pose2D> anchor_;  // the frozen end pose of the previous sub-map
  std::uint32_t next_id_ = 0;
};

}  // namespace sar_slam::core
