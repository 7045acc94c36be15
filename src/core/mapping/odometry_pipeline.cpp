#include "sar_slam/core/mapping/odometry_pipeline.h"

namespace sar_slam::core {

OdometryPipeline::OdometryPipeline(const GridOptions& options) : grid_(options) {}

bool OdometryPipeline::AddScan(const ScanInput& input) {
  // The odom frame is taken as the map frame: map -> odom is the identity for this pipeline.
  grid_.InsertScan(ScanToBeams(input.scan, input.odom_pose * input.laser_mount));
  trajectory_.emplace_back(input.scan.stamp, input.odom_pose);
  return true;
}

}  // namespace sar_slam::core
