// stereo_driver_node: a stereo pair on /stereo/{left,right}/image_raw + camera_info.
// Parameters: sar_slam/core/drivers/stereo_source.h.
//   scripts/run stereo_driver_node _source:=devices _left:=/dev/video0 _right:=/dev/video1
//     _left_camera_info_url:=file:///path/left.yaml _right_camera_info_url:=file:///path/right.yaml
//   (one command line)
//   scripts/run stereo_driver_node _source:=folders _left:=DIR/left _right:=DIR/right _rate:=5 ...
#include "sar_slam/ros/param_loader.h"
#include "sar_slam/ros/stereo_driver.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  namespace bridge = sar_slam::ros_bridge;
  ros::init(argc, argv, "stereo_driver");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  const auto options = bridge::LoadOptions<sar_slam::core::drivers::StereoDriverOptions>(private_nh);
  if (!options.ok()) {
    ROS_FATAL_STREAM(options.error() << "\nThe parameters are listed in sar_slam/core/drivers/stereo_source.h.");
    return 1;
  }
  bridge::StereoDriver driver(nh, private_nh, options.value());
  const sar_slam::core::Status started = driver.Start();
  if (!started.ok()) {
    ROS_FATAL_STREAM("stereo_driver cannot start: " << started.message());
    return 1;
  }
  ros::spin();
  driver.Shutdown();
  return 0;
}
