// The private parameters of the dpslam node (src/ros/dpslam_node.h), declared in the core like the
// other nodes' options so that config/dpslam.yaml is loaded and validated by the core's config test
// without a roscore. The filter's own options are the nested section `dpslam/`, with exactly the
// keys of offline_mapper.yaml's `dpslam:` section.
//
// The frame defaults equal ros_bridge::kMapFrame, kOdomFrame and kBaseFrame and the queue size
// ros_bridge::kScanQueueSize (node_constants.h; the core cannot include it): a ros_tests case
// checks that they agree.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/dpslam/submap.h"

#include <string>

namespace sar_slam::core {

struct DpSlamNodeOptions {
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  /// Seed of the filter's random engine; ~reset starts again from the same seed.
  int seed = 0;
  /// Seconds of scan time between /map updates (gmapping's map_update_interval).
  double map_update_interval = 5.0;
  /// Period of the map -> odom broadcast, s; at most 0.05 (20 Hz) so tf listeners never starve.
  double transform_publish_period = 0.05;
  /// map -> odom is stamped this far ahead of the clock, so a lookup at the newest sensor stamp
  /// finds it (gmapping's tf_delay, amcl's transform_tolerance).
  double transform_tolerance = 0.1;
  bool publish_map_to_odom = true;
  /// The best particle's trajectory (one pose per scan) on /trajectory with each /map update, as
  /// the launch's top level does (off when a level above dpslam publishes it).
  bool publish_trajectory = true;
  /// Scans the tf2_ros::MessageFilter keeps while their odometry is not yet in tf.
  int scan_queue_size = 100;
  /// Seconds between diagnostics (read by diagnostic_updater itself; declared so it is checked).
  double diagnostic_period = 1.0;
  DpSlamOptions dpslam;
  /// When the best particle's segment is frozen into a sub-map on /dpslam/submap; the keys of
  /// offline_mapper.yaml's `submap:` section.
  SubmapOptions submap;

  static const OptionSchema<DpSlamNodeOptions>& Schema();
  Status Validate() const { return Schema().Validate(*this); }
};

}  // namespace sar_slam::core
