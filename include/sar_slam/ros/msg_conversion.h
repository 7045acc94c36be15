// The one seam between ROS messages and the core's types. Every conversion lives here.
#pragma once

#include "sar_slam/core/geometry/pose2d.h"
#include "sar_slam/core/sensors/laser_scan.h"

#include <sensor_msgs/LaserScan.h>

namespace sar_slam::ros_bridge {

core::LaserScan FromRosScan(const sensor_msgs::LaserScan& msg);
sensor_msgs::LaserScan ToRosScan(const core::LaserScan& scan);

}  // namespace sar_slam::ros_bridge
