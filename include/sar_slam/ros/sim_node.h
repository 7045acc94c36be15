// The simulator as a ROS node: the robot of a scene driven by /cmd_vel, publishing what the real
// robot would (/scan, /odom, tf odom -> base_link, the stereo pair as CompressedImage with
// CameraInfo) plus /ground_truth/odom and /ground_truth/objects (never in tf) and /clock. The
// sensor frames below base_link come from robot_state_publisher and the robot's URDF, which the
// simulator's robot profiles agree with.
//
// Time: simulated. Every physics step advances /clock by 1 / physics_rate; realtime_factor paces
// the steps against the wall clock (1: real time, 4: four times faster, 0: fast mode, as fast as
// the CPU allows). Nodes must run with use_sim_time (sim.launch sets it).
#pragma once

#include "sar_slam/core/common/params.h"
#include "sar_slam/core/sim/simulator.h"

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <string>

namespace sar_slam::ros_bridge {

struct SimNodeOptions {
  std::string scene;             ///< required: a scene yaml path, or a name in config/scenes/
  double realtime_factor = 1.0;  ///< 0: fast mode
  double cmd_timeout = 0.5;      ///< s of simulated time; the robot stops when /cmd_vel goes silent
  std::string image_format = "jpeg";
  core::SimulatorOptions sim;

  static const core::OptionSchema<SimNodeOptions>& Schema();
};

class SimNode {
 public:
  /// @throws std::invalid_argument when the scene does not load (the message names the field).
  SimNode(ros::NodeHandle& nh, const SimNodeOptions& options, const core::SceneSpec& scene);

  /// Runs until ROS shuts down.
  void Run();

 private:
  void OnCommand(const geometry_msgs::Twist& twist);
  void Publish(const core::SimTick& tick);

  SimNodeOptions options_;
  core::SceneSpec scene_;
  core::Simulator sim_;
  ros::Publisher clock_, scan_, odom_, truth_, objects_, left_image_, right_image_, left_info_, right_info_;
  ros::Subscriber cmd_;
  tf2_ros::TransformBroadcaster tf_;
  double last_command_stamp_ = -1.0;
  std::size_t reported_collisions_ = 0;
};

}  // namespace sar_slam::ros_bridge
