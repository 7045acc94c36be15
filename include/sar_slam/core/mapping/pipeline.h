// The contract every mapping pipeline meets, so that offline_mapper (and the nodes) can run any of
// them on the same input and write the same outputs: `odometry` (this file's first
// implementation), then `dpslam`, then `full` (dpslam + iekf_submap + topo_graph).
#pragma once

#include "sar_slam/core/geometry/stamped_pose2d.h"
#include "sar_slam/core/grid/map_data.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <memory>
#include <string>

namespace sar_slam::core {

/// One laser scan with the odometry at its stamp.
struct ScanInput {
  LaserScan scan;
  Pose2D odom_pose;    ///< odom -> base_link at scan.stamp (behind odom_correction)
  Pose2D laser_mount;  ///< base_link -> laser frame (static)
  /// The measured odom frame in the one odom_pose is in: identity unless ScanGate::CheckOdometry
  /// bridged a jump of the odometry (odom_pose = odom_correction * measured).
  Pose2D odom_correction = Pose2D();
};

class MappingPipeline {
 public:
  virtual ~MappingPipeline() = default;

  /// The pipeline's name as given to offline_mapper --pipeline.
  virtual std::string name() const = 0;

  /// Processes one scan. Scans arrive in stamp order with a constant beam count (the caller drops
  /// and counts anything else). Returns false when the pipeline decided not to use the scan; then
  /// the scan adds no pose to the trajectory.
  virtual bool AddScan(const ScanInput& input) = 0;

  /// The current best estimate of the base_link pose in the map frame at every scan used, in order.
  virtual const Trajectory2D& trajectory() const = 0;

  /// The current map.
  virtual MapData Map() const = 0;
};

}  // namespace sar_slam::core
