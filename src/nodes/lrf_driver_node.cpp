// lrf_driver_node: a Hokuyo SCIP 2.0 laser (URG-04LX over USB serial, Ethernet models over TCP)
// published on /scan, with diagnostics on /diagnostics. Parameters: sar_slam/core/drivers/lrf.h.
//   scripts/run lrf_driver_node _port:=/dev/ttyACM0
//   scripts/run lrf_driver_node _transport:=tcp _host:=192.168.0.10
#include "sar_slam/ros/lrf_driver.h"
#include "sar_slam/ros/param_loader.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  namespace bridge = sar_slam::ros_bridge;
  ros::init(argc, argv, "lrf_driver");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  const auto options = bridge::LoadOptions<sar_slam::core::drivers::LrfDriverOptions>(private_nh);
  if (!options.ok()) {
    ROS_FATAL_STREAM(options.error() << "\nThe parameters are listed in sar_slam/core/drivers/lrf.h.");
    return 1;
  }
  bridge::LrfDriver driver(nh, private_nh, options.value());
  const sar_slam::core::Status started = driver.Start();
  if (!started.ok()) {
    ROS_FATAL_STREAM("lrf_driver cannot start: " << started.message());
    return 1;
  }
  ros::spin();
  driver.Shutdown();
  return 0;
}
