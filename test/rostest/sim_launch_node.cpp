// sim_launch.test's checks on a running sim.launch (collapsed_building): each condition is polled
// with a deadline, never slept on.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <functional>
#include <mutex>
#include <set>
#include <vector>

namespace {

// Polls `condition` until it holds or `seconds` of wall time have passed.
bool WaitFor(const std::function<bool()>& condition, double seconds) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (condition()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return condition();
}

TEST(SimLaunch, PublishesLikeARobotAndFollowsCmdVel) {
  ros::NodeHandle nh;
  std::mutex mutex;  // guards everything the callbacks fill
  std::vector<double> clock;
  sensor_msgs::LaserScan scan;
  nav_msgs::Odometry truth;
  sensor_msgs::Image image;
  sensor_msgs::CameraInfo info;
  std::size_t scans = 0, truths = 0, images = 0, infos = 0;
  std::set<std::string> tf_children;
  auto s1 = nh.subscribe<rosgraph_msgs::Clock>("/clock", 10, [&](const rosgraph_msgs::ClockConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    clock.push_back(m->clock.toSec());
  });
  auto s2 = nh.subscribe<sensor_msgs::LaserScan>("/scan", 10, [&](const sensor_msgs::LaserScanConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    scan = *m;
    ++scans;
  });
  auto s3 = nh.subscribe<nav_msgs::Odometry>("/ground_truth/odom", 10, [&](const nav_msgs::OdometryConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    truth = *m;
    ++truths;
  });
  auto s4 = nh.subscribe<sensor_msgs::Image>("/stereo/left/image_raw", 2, [&](const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    image = *m;
    ++images;
  });
  auto s5 = nh.subscribe<sensor_msgs::CameraInfo>("/stereo/right/camera_info", 2,
                                                  [&](const sensor_msgs::CameraInfoConstPtr& m) {
                                                    std::lock_guard<std::mutex> lock(mutex);
                                                    info = *m;
                                                    ++infos;
                                                  });
  auto s6 = nh.subscribe<tf2_msgs::TFMessage>("/tf", 100, [&](const tf2_msgs::TFMessageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& t : m->transforms) tf_children.insert(t.child_frame_id);
  });
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("/cmd_vel", 1);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  auto locked = [&](const std::function<bool()>& f) {
    return [&, f] {
      std::lock_guard<std::mutex> lock(mutex);
      return f();
    };
  };

  ASSERT_TRUE(WaitFor(locked([&] { return clock.size() > 10 && clock.back() - clock.front() > 2.0; }), 40.0))
      << "simulated time did not advance 2 s";
  ASSERT_TRUE(WaitFor(locked([&] { return scans > 0 && truths > 0; }), 10.0)) << "no scan or ground truth";
  double start_x = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(scan.ranges.size(), 683u);
    EXPECT_EQ(scan.header.frame_id, "base_laser");
    EXPECT_NEAR(scan.angle_increment, 2.0 * M_PI / 1024.0, 1e-6);
    start_x = truth.pose.pose.position.x;
    EXPECT_NEAR(start_x, 1.5, 1e-9);  // the scene's start: nothing has moved the robot yet
    EXPECT_EQ(truth.header.frame_id, "world");
  }
  geometry_msgs::Twist forward;
  forward.linear.x = 0.4;
  EXPECT_TRUE(WaitFor(locked([&] {
                        cmd.publish(forward);
                        return truth.pose.pose.position.x > start_x + 0.5;
                      }),
                      40.0))
      << "/cmd_vel did not move the robot 0.5 m";
  ASSERT_TRUE(WaitFor(locked([&] { return images > 0 && infos > 0; }), 40.0)) << "no raw image or camera info";
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(image.width, 640u);
  EXPECT_EQ(image.height, 480u);
  EXPECT_EQ(image.encoding, "bgr8");
  EXPECT_LT(info.P[3], 0.0);  // the right camera: Tx = -fx * baseline
  // Only odometry in /tf; the ground truth never.
  EXPECT_EQ(tf_children, std::set<std::string>{"base_link"});
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_launch_check");
  return RUN_ALL_TESTS();
}
