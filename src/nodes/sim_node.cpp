// sim_node: the simulated robot of a scene (see ros/sim_node.h).
//   roslaunch sar_slam sim.launch scene:=office_loop     or
//   scripts/run sim_node _scene:=collapsed_building _realtime_factor:=0 _sim/seed:=3
#include "sar_slam/ros/param_loader.h"
#include "sar_slam/ros/sim_node.h"

#include <ros/package.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  namespace bridge = sar_slam::ros_bridge;
  ros::init(argc, argv, "sim");
  ros::NodeHandle nh;
  const auto options = bridge::LoadOptions<bridge::SimNodeOptions>(ros::NodeHandle("~"));
  if (!options.ok()) {
    ROS_FATAL_STREAM(options.error() << "\nusage: roslaunch sar_slam sim.launch scene:=office_loop");
    return 1;
  }
  std::string path = options.value().scene;
  if (path.find('/') == std::string::npos) path = ros::package::getPath("sar_slam") + "/config/scenes/" + path + ".yaml";
  const auto scene = sar_slam::core::LoadScene(path);
  if (!scene.ok()) {
    ROS_FATAL_STREAM("sim: cannot load the scene:\n" << scene.error());
    return 1;
  }
  bridge::SimNode node(nh, options.value(), scene.value());
  ROS_INFO_STREAM("sim: " << scene.value().name << ", robot " << options.value().sim.robot << ", laser "
                          << options.value().sim.laser << ", realtime factor " << options.value().realtime_factor);
  node.Run();
  return 0;
}
