#include "sar_slam/ros/msg_conversion.h"

namespace sar_slam::ros_bridge {

core::LaserScan FromRosScan(const sensor_msgs::LaserScan& msg) {
  core::LaserScan scan;
  scan.stamp = msg.header.stamp.toSec();
  scan.frame_id = msg.header.frame_id;
  scan.angle_min = msg.angle_min;
  scan.angle_increment = msg.angle_increment;
  scan.time_increment = msg.time_increment;
  scan.scan_time = msg.scan_time;
  scan.range_min = msg.range_min;
  scan.range_max = msg.range_max;
  scan.ranges = msg.ranges;
  scan.intensities = msg.intensities;
  return scan;
}

sensor_msgs::LaserScan ToRosScan(const core::LaserScan& scan) {
  sensor_msgs::LaserScan msg;
  msg.header.stamp.fromSec(scan.stamp);
  msg.header.frame_id = scan.frame_id;
  msg.angle_min = scan.angle_min;
  msg.angle_increment = scan.angle_increment;
  msg.angle_max = static_cast<float>(scan.AngleMax());
  msg.time_increment = scan.time_increment;
  msg.scan_time = scan.scan_time;
  msg.range_min = scan.range_min;
  msg.range_max = scan.range_max;
  msg.ranges = scan.ranges;
  msg.intensities = scan.intensities;
  return msg;
}

}  // namespace sar_slam::ros_bridge
