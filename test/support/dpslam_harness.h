// The harness of the dpslam node's rostests (dpslam_bad_input, dpslam_overload): a robot standing at
// the centre of a 6 m x 6 m square room, its scans and tf published by the test node, and what the
// dpslam node reports (/diagnostics, /map, map -> odom, /dpslam/pose) collected on one queue that the
// test serves while it waits. No sleeps: a test waits for a condition, with a deadline.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sar_slam::test {

constexpr std::size_t kBeams = 181;
constexpr double kHalfRoom = 3.0;  // m
constexpr double kWaitSeconds = 20.0;

// Everything the test observes, served from one queue while it waits.
struct Harness {
  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  ros::Publisher scan_pub, tf_pub, tf_static_pub;
  ros::Subscriber diagnostics_sub, map_sub, tf_sub, pose_sub;
  std::map<std::string, std::string> diagnostics;  // the latest DP-SLAM status values
  std::size_t diagnostics_received = 0;
  std::optional<nav_msgs::OccupancyGrid> map;
  std::vector<ros::Time> map_to_odom_stamps;
  std::optional<geometry_msgs::Transform> map_to_odom;  // the latest
  std::vector<ros::Time> pose_stamps;  // of /dpslam/pose: one per scan processed
  ros::Time t0;
  std::size_t sent = 0;

  Harness() {
    nh.setCallbackQueue(&queue);
    scan_pub = nh.advertise<sensor_msgs::LaserScan>("/scan", 100);
    tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
    tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
    diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          for (const diagnostic_msgs::DiagnosticStatus& status : msg->status) {
            if (status.name.find("DP-SLAM") == std::string::npos) continue;
            diagnostics.clear();
            for (const diagnostic_msgs::KeyValue& kv : status.values) diagnostics[kv.key] = kv.value;
            ++diagnostics_received;
          }
        });
    map_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
        "/map", 10, [this](const nav_msgs::OccupancyGrid::ConstPtr& msg) { map = *msg; });
    pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        "/dpslam/pose", 1000, [this](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
          pose_stamps.push_back(msg->header.stamp);
        });
    tf_sub = nh.subscribe<tf2_msgs::TFMessage>("/tf", 1000, [this](const tf2_msgs::TFMessage::ConstPtr& msg) {
      for (const geometry_msgs::TransformStamped& t : msg->transforms) {
        if (t.header.frame_id == "map" && t.child_frame_id == "odom") {
          map_to_odom_stamps.push_back(t.header.stamp);
          map_to_odom = t.transform;
        }
      }
    });
  }

  bool WaitFor(const std::function<bool()>& done, double seconds = kWaitSeconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (!done() && ros::ok() && ros::WallTime::now() < deadline) queue.callAvailable(ros::WallDuration(0.02));
    return done();
  }

  std::uint64_t Count(const std::string& key) const {
    const auto it = diagnostics.find(key);
    return it == diagnostics.end() ? 0 : std::stoull(it->second);
  }

  // Received, and processed, dropped or waiting: every scan sent has an outcome.
  bool Accounted() const {
    return Count("scans received") == sent &&
           Count("scans processed") + Count("scans dropped") + Count("scans waiting for tf") == sent;
  }

  void Send(const sensor_msgs::LaserScan& scan) {
    scan_pub.publish(scan);
    ++sent;
    ASSERT_TRUE(WaitFor([this] { return Accounted(); })) << "scan " << sent << " not accounted for";
  }

  sensor_msgs::LaserScan Scan(const ros::Time& stamp, std::size_t beams = kBeams,
                              const std::string& frame = "base_laser") const {
    sensor_msgs::LaserScan scan;
    scan.header.stamp = stamp;
    scan.header.frame_id = frame;
    scan.angle_min = static_cast<float>(-M_PI / 2);
    scan.angle_increment = static_cast<float>(M_PI / (beams - 1));
    scan.angle_max = static_cast<float>(M_PI / 2);
    scan.range_min = 0.05f;
    scan.range_max = 10.0f;
    for (std::size_t i = 0; i < beams; ++i) {
      const double a = scan.angle_min + i * scan.angle_increment;
      scan.ranges.push_back(static_cast<float>(kHalfRoom / std::max(std::abs(std::cos(a)), std::abs(std::sin(a)))));
    }
    return scan;
  }

  ros::Time Stamp(double seconds_after_t0) const { return t0 + ros::Duration(seconds_after_t0); }
};

inline geometry_msgs::TransformStamped Identity(const ros::Time& stamp, const std::string& parent,
                                                const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.rotation.w = 1.0;
  return t;
}

// The robot stands still at the room's centre for the whole test: odom -> base_link the identity at
// every 0.05 s from 1 s before t0 to 20 s after it (one message), base_link -> base_laser static.
inline void PublishStandingRobot(Harness& h) {
  tf2_msgs::TFMessage odometry;
  for (int i = -20; i <= 400; ++i) odometry.transforms.push_back(Identity(h.Stamp(0.05 * i), "odom", "base_link"));
  h.tf_pub.publish(odometry);
  tf2_msgs::TFMessage mount;
  mount.transforms.push_back(Identity(ros::Time(0), "base_link", "base_laser"));
  h.tf_static_pub.publish(mount);
}

}  // namespace sar_slam::test
