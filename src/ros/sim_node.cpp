#include "sar_slam/ros/sim_node.h"

#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/node_constants.h"
#include "sar_slam/ros/sim_messages.h"

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>

#include <cmath>

namespace sar_slam::ros_bridge {

const core::OptionSchema<SimNodeOptions>& SimNodeOptions::Schema() {
  using O = SimNodeOptions;
  static const core::OptionSchema<O> schema =
      core::OptionSchema<O>()
          .String("scene", &O::scene, {}, "scene yaml, or the name of one in config/scenes/")
          .Required()
          .Double("realtime_factor", &O::realtime_factor, core::Range::Closed(0.0, 1000.0),
                  "simulated seconds per wall second; 0 runs as fast as possible")
          .Double("cmd_timeout", &O::cmd_timeout, core::Range::OpenClosed(0.0, 60.0),
                  "stop the robot when no /cmd_vel arrived for this long (simulated s)")
          .String("image_format", &O::image_format, {"jpeg", "png"}, "compression of the stereo images")
          .Nested("sim", &O::sim);
  return schema;
}

SimNode::SimNode(ros::NodeHandle& nh, const SimNodeOptions& options, const core::SceneSpec& scene)
    : options_(options), scene_(scene), sim_(scene, options.sim) {
  clock_ = nh.advertise<rosgraph_msgs::Clock>(kClockTopic, 10);
  scan_ = nh.advertise<sensor_msgs::LaserScan>(kScanTopic, kPublisherQueueSize);
  odom_ = nh.advertise<nav_msgs::Odometry>(kOdomTopic, kPublisherQueueSize);
  truth_ = nh.advertise<nav_msgs::Odometry>(kGroundTruthOdomTopic, kPublisherQueueSize);
  objects_ = nh.advertise<visualization_msgs::MarkerArray>(kGroundTruthObjectsTopic, kLatchedQueueSize, true);
  left_image_ = nh.advertise<sensor_msgs::CompressedImage>(kStereoLeftCompressedTopic, kImageQueueSize);
  right_image_ = nh.advertise<sensor_msgs::CompressedImage>(kStereoRightCompressedTopic, kImageQueueSize);
  left_info_ = nh.advertise<sensor_msgs::CameraInfo>(kStereoLeftCameraInfoTopic, kImageQueueSize);
  right_info_ = nh.advertise<sensor_msgs::CameraInfo>(kStereoRightCameraInfoTopic, kImageQueueSize);
  cmd_ = nh.subscribe(kCmdVelTopic, 10, &SimNode::OnCommand, this);
}

void SimNode::OnCommand(const geometry_msgs::Twist& twist) {
  if (!std::isfinite(twist.linear.x) || !std::isfinite(twist.angular.z)) {
    ROS_WARN_THROTTLE(5.0, "sim: /cmd_vel with a non-finite velocity ignored; the robot stops");
    sim_.SetCommand(0.0, 0.0);
    return;
  }
  sim_.SetCommand(twist.linear.x, twist.angular.z);
  last_command_stamp_ = sim_.stamp();
}

void SimNode::Publish(const core::SimTick& tick) {
  const ros::Time stamp = ToRosTime(tick.stamp);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_.publish(clock);
  if (tick.odom_due) {
    const core::SimRobot& robot = sim_.robot();
    Odometry2D odom;
    odom.stamp = tick.stamp;
    odom.frame_id = kOdomFrame;
    odom.child_frame_id = kBaseFrame;
    odom.pose = robot.odom();
    odom.twist = Eigen::Vector3d(robot.linear_velocity(), 0.0, robot.angular_velocity());
    odom_.publish(ToRosOdometry(odom));
    tf_.sendTransform(ToRosTransformStamped(robot.odom(), tick.stamp, kOdomFrame, kBaseFrame));
    Odometry2D truth = odom;
    truth.frame_id = "world";
    truth.pose = robot.truth();
    truth_.publish(ToRosOdometry(truth));
  }
  if (tick.laser_due) {
    core::LaserScan scan = sim_.Scan();
    scan.frame_id = kLaserFrame;
    scan_.publish(ToRosScan(scan));
  }
  // Rendering costs tens of milliseconds: only when someone listens.
  const bool camera_wanted = left_image_.getNumSubscribers() + right_image_.getNumSubscribers() > 0;
  if (tick.stereo_due && camera_wanted) {
    const core::StereoPair pair = sim_.Stereo();
    left_image_.publish(ToCompressedImage(pair.left, options_.image_format, tick.stamp, kStereoLeftOpticalFrame));
    right_image_.publish(ToCompressedImage(pair.right, options_.image_format, tick.stamp, kStereoRightOpticalFrame));
  }
  if (tick.stereo_due) {
    left_info_.publish(ToCameraInfo(sim_.options().camera, false, tick.stamp, kStereoLeftOpticalFrame));
    right_info_.publish(ToCameraInfo(sim_.options().camera, true, tick.stamp, kStereoRightOpticalFrame));
  }
}

void SimNode::Run() {
  objects_.publish(ObjectMarkers(scene_, sim_.stamp(), "world"));
  const double dt = 1.0 / sim_.options().physics_rate;
  ros::WallTime next = ros::WallTime::now();
  while (ros::ok()) {
    ros::spinOnce();
    if (last_command_stamp_ >= 0.0 && sim_.stamp() - last_command_stamp_ > options_.cmd_timeout) {
      sim_.SetCommand(0.0, 0.0);
      last_command_stamp_ = -1.0;
    }
    const core::SimTick tick = sim_.Step();
    if (sim_.robot().collisions() > reported_collisions_) {
      reported_collisions_ = sim_.robot().collisions();
      ROS_WARN_STREAM_THROTTLE(2.0, "sim: collision at " << sim_.robot().truth() << ": the robot stopped ("
                                                          << reported_collisions_ << " so far)");
    }
    Publish(tick);
    if (options_.realtime_factor > 0.0) {
      next += ros::WallDuration(dt / options_.realtime_factor);
      const ros::WallTime now = ros::WallTime::now();
      if (next > now) {
        (next - now).sleep();
      } else if ((now - next).toSec() > 1.0) {
        next = now;  // far behind (rendering): do not try to catch up in a burst
      }
    }
  }
}

}  // namespace sar_slam::ros_bridge
