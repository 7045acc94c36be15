#include "sar_slam/core/mapping/odometry_pipeline.h"

namespace sar_slam::core {

const OptionSchema<OdometryPipelineOptions>& OdometryPipelineOptions::Schema() {
  static const OptionSchema<OdometryPipelineOptions> schema =
      OptionSchema<OdometryPipelineOptions>().Nested("grid", &OdometryPipelineOptions::grid);
  return schema;
}

OdometryPipeline::OdometryPipeline(const OdometryPipelineOptions& options) : grid_(options.grid) {}

bool OdometryPipeline::AddScan(const ScanInput& input) {
  // The odom frame is taken as the map frame: map -> odom is the identity for this pipeline.
  grid_.InsertScan(ScanToBeams(input.scan, input.odom_pose * input.laser_mount));
  trajectory_.emplace_back(input.scan.stamp, input.odom_pose);
  return true;
}

}  // namespace sar_slam::core
