// Serves a saved map the way map_server does (Debian 12 ships no map_server): a map_server yaml and
// its image become a latched nav_msgs/OccupancyGrid on /map, a latched nav_msgs/MapMetaData on
// /map_metadata and the nav_msgs/GetMap service static_map, so rviz, the planner and anything
// written for map_server find the map where they expect it.
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/ros/node_constants.h"

#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/service_server.h>

#include <string>

namespace sar_slam::ros_bridge {

/// The private parameters of map_publisher_node.
struct MapPublisherOptions {
  std::string yaml;             ///< ~yaml (required): the map_server yaml file
  std::string frame_id = kMapFrame;  ///< ~frame_id: header.frame_id of the map
  static const core::OptionSchema<MapPublisherOptions>& Schema();
};

/// What map_server publishes for one map file.
struct MapMessages {
  nav_msgs::OccupancyGrid map;
  nav_msgs::MapMetaData metadata;  ///< equal to map.info
};

/// Reads a map_server yaml and the image it names (core::LoadMap: trinary, scale and raw modes,
/// negate, thresholds) into the messages.
/// @param yaml_path  the yaml file; a relative `image:` is taken relative to its folder.
/// @param frame_id   header.frame_id of the grid.
/// @param stamp      header.stamp and info.map_load_time, seconds.
/// @throws core::MapIoError naming the file, and the field for a malformed yaml, when a file is
///         missing, unreadable or malformed; std::out_of_range when `stamp` does not fit a
///         ros::Time (as ToRosTime).
MapMessages LoadMapMessages(const std::string& yaml_path, const std::string& frame_id, double stamp);

/// Publishes `messages` once, latched, and answers static_map with them, for as long as it lives.
class MapPublisher {
 public:
  /// Advertises kMapTopic and kMapMetadataTopic (node_constants.h; remappable) and the service
  /// static_map in `nh`'s namespace.
  MapPublisher(ros::NodeHandle& nh, MapMessages messages);

 private:
  bool ServeMap(nav_msgs::GetMap::Request& request, nav_msgs::GetMap::Response& response);

  MapMessages messages_;
  ros::Publisher map_publisher_;
  ros::Publisher metadata_publisher_;
  ros::ServiceServer map_service_;
};

}  // namespace sar_slam::ros_bridge
