// image_republisher_node: sensor_msgs/CompressedImage -> sensor_msgs/Image (bgr8), for rviz and
// nodes that want raw images; Debian 12 ships no compressed_image_transport to do it.
//   scripts/run image_republisher_node in:=/stereo/left/image_raw/compressed out:=/stereo/left/image_raw
#include "sar_slam/ros/sim_messages.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "image_republisher");
  ros::NodeHandle nh;
  ros::Publisher out = nh.advertise<sensor_msgs::Image>("out", 2);
  std::size_t failures = 0;
  ros::Subscriber in = nh.subscribe<sensor_msgs::CompressedImage>(
      "in", 2, [&](const sensor_msgs::CompressedImageConstPtr& msg) {
        std::string error;
        const auto raw = sar_slam::ros_bridge::DecompressImage(*msg, &error);
        if (!raw) {
          ++failures;
          ROS_WARN_STREAM_THROTTLE(5.0, "image_republisher: dropped an image (" << failures << " so far): " << error);
          return;
        }
        out.publish(*raw);
      });
  ros::spin();
  return 0;
}
