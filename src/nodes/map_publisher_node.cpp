// map_publisher_node: serves a saved map_server map (yaml + pgm) on /map, /map_metadata and
// static_map, in place of map_server, which Debian does not ship.
//   scripts/run map_publisher_node _yaml:=/path/to/map.yaml [_frame_id:=map]
#include "sar_slam/ros/map_publisher.h"
#include "sar_slam/ros/param_loader.h"

#include <ros/ros.h>

#include <exception>
#include <utility>

int main(int argc, char** argv) {
  namespace bridge = sar_slam::ros_bridge;
  ros::init(argc, argv, "map_publisher");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");

  const auto options = bridge::LoadOptions<bridge::MapPublisherOptions>(private_nh);
  if (!options.ok()) {
    ROS_FATAL_STREAM(options.error() << "\nusage: scripts/run map_publisher_node _yaml:=MAP.yaml, or "
                                        "roslaunch sar_slam replay.launch bag:=BAG map_yaml:=MAP.yaml");
    return 1;
  }
  bridge::MapMessages messages;
  try {
    messages = bridge::LoadMapMessages(options.value().yaml, options.value().frame_id,
                                       ros::Time::now().toSec());
  } catch (const std::exception& error) {
    ROS_FATAL_STREAM(private_nh.getNamespace() << ": cannot serve the map: " << error.what()
                     << "\nCheck ~yaml: it must name a map_server yaml whose image is beside it.");
    return 1;
  }
  const nav_msgs::MapMetaData info = messages.metadata;
  bridge::MapPublisher publisher(nh, std::move(messages));
  ROS_INFO_STREAM("serving " << options.value().yaml << ": " << info.width << " x " << info.height
                  << " cells of " << info.resolution << " m in frame " << options.value().frame_id);
  ros::spin();
  return 0;
}
