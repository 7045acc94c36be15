#include "sar_slam/core/dpslam/submap.h"

#include "sar_slam/core/grid/occupancy_grid.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sar_slam::core {

GridOptions SubmapOptions::DefaultGrid() {
  GridOptions grid;
  grid.max_usable_range = 15.0;
  return grid;
}

const OptionSchema<SubmapOptions>& SubmapOptions::Schema() {
  using O = SubmapOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .Double("max_distance", &O::max_distance, Range::OpenClosed(0.0, 1000.0),
                  "a sub-map ends once the odometry travelled this far since its start, metres")
          .Double("max_rotation", &O::max_rotation, Range::OpenClosed(0.0, 100.0),
                  "... or turned this much (sum of |heading changes|), radians")
          .Int("max_scans", &O::max_scans, Range::Closed(2, 100000),
               "... or holds this many scans, both boundary scans included")
          .Nested("grid", &O::grid);
  return schema;
}

Pose2D Submap::relative() const { return Between(start.pose, end.pose); }

Eigen::Matrix3d CloudCovarianceInFrame(const std::vector<WeightedPose>& cloud, const Pose2D& frame) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  if (cloud.size() < 2) return covariance;
  double total = 0.0;
  for (const WeightedPose& p : cloud) total += p.weight;
  if (!(total > 0.0)) throw std::invalid_argument("CloudCovarianceInFrame: the particle weights sum to " + std::to_string(total));
  // Each pose in `frame`, its heading as a difference to the first particle's, so that a cloud
  // straddling +-pi has no jump.
  std::vector<Eigen::Vector3d> local;
  local.reserve(cloud.size());
  const Pose2D reference = Between(frame, cloud.front().pose);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const WeightedPose& p : cloud) {
    const Pose2D r = Between(frame, p.pose);
    local.emplace_back(r.x, r.y, reference.theta + AngleDiff(r.theta, reference.theta));
    mean += (p.weight / total) * local.back();
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d d = local[i] - mean;
    covariance += (cloud[i].weight / total) * d * d.transpose();
  }
  // Exactly symmetric whatever the rounding of the sums.
  return 0.5 * (covariance + covariance.transpose());
}

SubmapCutter::SubmapCutter(const SubmapOptions& options, std::uint32_t first_id)
    : options_(options), next_id_(first_id) {
  const Status status = options.Validate();
  if (!status.ok()) throw std::invalid_argument("SubmapCutter: " + status.message());
}

bool SubmapCutter::Push(const LaserScan& scan, const Pose2D& odom_pose, const Pose2D& mount) {
  if (last_odom_) {
    const Pose2D step = Between(*last_odom_, odom_pose);
    distance_ += std::hypot(step.x, step.y);
    rotation_ += std::abs(step.theta);
  }
  last_odom_ = odom_pose;
  segment_.push_back({scan, mount});
  ++scans_pushed_;
  return segment_.size() >= 2 &&
         (distance_ >= options_.max_distance || rotation_ >= options_.max_rotation ||
          segment_.size() >= static_cast<std::size_t>(options_.max_scans));
}

Submap SubmapCutter::Cut(const Trajectory2D& best_trajectory, const std::vector<WeightedPose>& particles) {
  return BuildSubmapGrid(Freeze(best_trajectory, particles));
}

Submap BuildSubmapGrid(const FrozenSubmap& frozen) {
  Submap submap = frozen.submap;
  OccupancyGrid grid(frozen.grid);
  for (const FrozenSubmap::Scan& s : frozen.scans) grid.InsertScan(ScanToBeams(s.scan, s.laser_in_start));
  submap.grid = grid.ToMapData();
  return submap;
}

FrozenSubmap SubmapCutter::Freeze(const Trajectory2D& best_trajectory, const std::vector<WeightedPose>& particles) {
  if (best_trajectory.size() != scans_pushed_) {
    throw std::invalid_argument("SubmapCutter::Cut: the best trajectory has " + std::to_string(best_trajectory.size()) +
                                " poses for " + std::to_string(scans_pushed_) + " scans pushed");
  }
  if (segment_.size() < 2) {
    throw std::invalid_argument("SubmapCutter::Cut: a sub-map needs two scans, the segment has " +
                                std::to_string(segment_.size()));
  }
  const Pose2D lineage_start = best_trajectory[first_index_].pose;
  const Pose2D start = anchor_ ? *anchor_ : lineage_start;

  FrozenSubmap frozen;
  frozen.grid = options_.grid;
  Submap& submap = frozen.submap;
  submap.id = next_id_++;
  for (std::size_t k = 0; k < segment_.size(); ++k) {
    const StampedPose2D& best = best_trajectory[first_index_ + k];
    // The first pose is the anchor itself, not start ⊕ (a rounded identity): boundaries are equal.
    const Pose2D in_start = k == 0 ? Pose2D() : Between(lineage_start, best.pose);
    submap.trajectory.emplace_back(best.stamp, k == 0 ? start : start * in_start);
    // The segment's scans move into the frozen sub-map; the last stays as the next one's first.
    const Pose2D laser = in_start * segment_[k].mount;
    frozen.scans.push_back({k + 1 < segment_.size() ? std::move(segment_[k].scan) : segment_[k].scan, laser});
  }
  submap.start = submap.trajectory.front();
  submap.end = submap.trajectory.back();
  // The cloud is where the particles are now, at the segment's last scan; the best particle's
  // start pose is the frame (the particles' own start poses are not part of the filter's API).
  submap.relative_covariance = CloudCovarianceInFrame(particles, lineage_start);

  // The next segment starts with this one's last scan, at its frozen pose.
  SegmentScan boundary = std::move(segment_.back());
  segment_.clear();
  segment_.push_back(std::move(boundary));
  first_index_ = scans_pushed_ - 1;
  anchor_ = submap.end.pose;
  distance_ = 0.0;
  rotation_ = 0.0;
  return frozen;
}

}  // namespace sar_slam::core
