#include "sar_slam/core/dpslam/dpslam_node_options.h"

#include <limits>

namespace sar_slam::core {

const OptionSchema<DpSlamNodeOptions>& DpSlamNodeOptions::Schema() {
  using O = DpSlamNodeOptions;
  static const OptionSchema<O> schema =
      OptionSchema<O>()
          .String("map_frame", &O::map_frame, {}, "frame of the map and of /dpslam/pose")
          .String("odom_frame", &O::odom_frame, {}, "odometry frame; scans wait in tf until odom -> base_frame covers them")
          .String("base_frame", &O::base_frame, {}, "robot body frame")
          .Int("seed", &O::seed, Range::Closed(0, std::numeric_limits<int>::max()),
               "seed of the particle filter's random engine")
          .Double("map_update_interval", &O::map_update_interval, Range::OpenClosed(0.0, 3600.0),
                  "scan-time seconds between /map updates")
          .Double("transform_publish_period", &O::transform_publish_period, Range::OpenClosed(0.0, 0.05),
                  "period of the map -> odom broadcast, s (20 Hz or faster)")
          .Double("transform_tolerance", &O::transform_tolerance, Range::Closed(0.0, 10.0),
                  "map -> odom is stamped this far ahead of the clock, s")
          .Bool("publish_map_to_odom", &O::publish_map_to_odom, "broadcast map -> odom on tf")
          .Bool("publish_trajectory", &O::publish_trajectory,
                "publish the best particle's trajectory on /trajectory with each /map update")
          .Int("scan_queue_size", &O::scan_queue_size, Range::Closed(1, 10000),
               "scans kept while waiting for tf; older ones are dropped and counted")
          .Double("diagnostic_period", &O::diagnostic_period, Range::OpenClosed(0.0, 60.0),
                  "seconds between /diagnostics reports (read by diagnostic_updater)")
          .Nested("dpslam", &O::dpslam)
          .Nested("submap", &O::submap)
          .Rule("frame names are not empty", {"map_frame", "odom_frame", "base_frame"},
                [](const O& o) { return !o.map_frame.empty() && !o.odom_frame.empty() && !o.base_frame.empty(); })
          .Rule("map_frame, odom_frame and base_frame differ", {"map_frame", "odom_frame", "base_frame"},
                [](const O& o) {
                  return o.map_frame != o.odom_frame && o.odom_frame != o.base_frame && o.map_frame != o.base_frame;
                });
  return schema;
}

}  // namespace sar_slam::core
