// Records a simulated run into a bag in simulated time: the Simulator drives the robot along a
// route's waypoints and every sensor output goes through the BagWriter, so the same scene, options
// and seed give a byte-identical bag.
//
//   /scan, /odom, /tf, /tf_static, /ground_truth/odom        as BagWriter writes them
//   /stereo/{left,right}/image_raw/compressed                 sensor_msgs/CompressedImage
//   /stereo/{left,right}/camera_info                          sensor_msgs/CameraInfo
//   /ground_truth/objects                                     visualization_msgs/MarkerArray, once
// tf_static: base_link -> base_laser, base_link -> stereo_link (at the camera height),
// stereo_link -> stereo_{left,right}_optical_frame.
#pragma once

#include "sar_slam/core/sim/simulator.h"
#include "sar_slam/ros/node_constants.h"

#include <cstddef>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {

struct ScenarioOptions {
  core::SimulatorOptions sim;
  std::vector<Eigen::Vector2d> route;
  double duration = 0.0;  ///< s of simulated time; 0: until the route is driven (bounded, see Record)
  std::string image_format = "jpeg";  ///< png or jpeg
};

struct ScenarioSummary {
  std::size_t scans = 0, odometry = 0, stereo_pairs = 0, collisions = 0;
  double seconds = 0.0;
  bool route_completed = false;
};

/// Runs the scenario and writes `bag_path`. Without a duration it stops one second after the last
/// waypoint, or after 3 x (route length / max speed) + 60 s if the robot gets stuck.
/// @throws BagWriterError when the bag cannot be written; std::invalid_argument for bad options.
ScenarioSummary RecordScenario(const core::SceneSpec& scene, const ScenarioOptions& options,
                               const std::string& bag_path);

}  // namespace sar_slam::ros_bridge
