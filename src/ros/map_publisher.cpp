#include "sar_slam/ros/map_publisher.h"

#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/ros/msg_conversion.h"

#include <utility>

namespace sar_slam::ros_bridge {

const core::OptionSchema<MapPublisherOptions>& MapPublisherOptions::Schema() {
  static const core::OptionSchema<MapPublisherOptions> schema =
      core::OptionSchema<MapPublisherOptions>()
          .String("yaml", &MapPublisherOptions::yaml, {},
                  "map_server yaml file of the map to serve (its image: is relative to it)")
          .Required()
          .String("frame_id", &MapPublisherOptions::frame_id, {}, "header.frame_id of the map")
          .Rule("yaml is not empty", {"yaml"},
                [](const MapPublisherOptions& options) { return !options.yaml.empty(); })
          .Rule("frame_id is not empty", {"frame_id"},
                [](const MapPublisherOptions& options) { return !options.frame_id.empty(); });
  return schema;
}

MapMessages LoadMapMessages(const std::string& yaml_path, const std::string& frame_id, double stamp) {
  const core::MapData map = core::LoadMap(yaml_path);
  MapMessages messages;
  messages.map = ToRosOccupancyGrid(map, stamp, frame_id);
  messages.metadata = messages.map.info;
  return messages;
}

MapPublisher::MapPublisher(ros::NodeHandle& nh, MapMessages messages)
    : messages_(std::move(messages)) {
  // Latched, as map_server does: a subscriber that comes later (rviz, a planner) still gets the map.
  map_publisher_ = nh.advertise<nav_msgs::OccupancyGrid>(kMapTopic, kLatchedQueueSize, true);
  metadata_publisher_ = nh.advertise<nav_msgs::MapMetaData>(kMapMetadataTopic, kLatchedQueueSize, true);
  map_service_ = nh.advertiseService("static_map", &MapPublisher::ServeMap, this);
  metadata_publisher_.publish(messages_.metadata);
  map_publisher_.publish(messages_.map);
}

bool MapPublisher::ServeMap(nav_msgs::GetMap::Request& /*request*/, nav_msgs::GetMap::Response& response) {
  response.map = messages_.map;
  return true;
}

}  // namespace sar_slam::ros_bridge
