// Probe of stereo_folders.test: stereo_driver playing ../shared/datasets/stereo/rtabmap_rect.
// Collects 6 pairs (the four messages of a pair share one stamp, as message_filters' ExactTime
// policy needs) and checks
// each against the files: the images are the folder's pairs in name order (50, 60, 50, ...), and
// the CameraInfo is the calibration YAML's (fx = fy = 487.60873413085938, cx = 318.11621093750000,
// cy = 249.44424438476562, 640 x 480; the right projection carries the baseline).
#include "../support/datasets.h"

#include <cv_bridge/cv_bridge.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <map>
#include <vector>

namespace {

using sensor_msgs::CameraInfo;
using sensor_msgs::Image;

struct Pair {
  Image::ConstPtr left, right;
  CameraInfo::ConstPtr left_info, right_info;
};

TEST(StereoFolders, PublishesSynchronizedPairsWithTheCalibration) {
  SAR_SLAM_REQUIRE_DATASET(left_yaml, "stereo/rtabmap_rect/left.yaml");
  const std::string folder = left_yaml.substr(0, left_yaml.rfind('/'));
  ros::NodeHandle nh;
  // Messages by stamp; a pair is complete when all four arrived.
  std::map<ros::Time, Pair> partial;
  std::vector<Pair> pairs;
  const auto complete = [&](const ros::Time& stamp) {
    const Pair& p = partial[stamp];
    if (p.left && p.right && p.left_info && p.right_info) {
      pairs.push_back(p);
      partial.erase(stamp);
    }
  };
  ros::Subscriber subs[] = {
      nh.subscribe<Image>("/stereo/left/image_raw", 10,
                          [&](const Image::ConstPtr& m) { partial[m->header.stamp].left = m; complete(m->header.stamp); }),
      nh.subscribe<Image>("/stereo/right/image_raw", 10,
                          [&](const Image::ConstPtr& m) { partial[m->header.stamp].right = m; complete(m->header.stamp); }),
      nh.subscribe<CameraInfo>("/stereo/left/camera_info", 10, [&](const CameraInfo::ConstPtr& m) {
        partial[m->header.stamp].left_info = m;
        complete(m->header.stamp);
      }),
      nh.subscribe<CameraInfo>("/stereo/right/camera_info", 10, [&](const CameraInfo::ConstPtr& m) {
        partial[m->header.stamp].right_info = m;
        complete(m->header.stamp);
      })};
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && pairs.size() < 6 && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GE(pairs.size(), 6u);

  // The files, to identify which pair each message is.
  std::map<std::string, std::pair<cv::Mat, cv::Mat>> files;
  for (const char* name : {"50.jpg", "60.jpg"}) {
    files[name] = {cv::imread(folder + "/left/" + name), cv::imread(folder + "/right/" + name)};
    ASSERT_FALSE(files[name].first.empty());
  }
  std::vector<std::string> order;
  double last = 0.0;
  for (const Pair& p : pairs) {
    EXPECT_EQ(p.left->header.stamp, p.right->header.stamp);
    EXPECT_GT(p.left->header.stamp.toSec(), last);
    last = p.left->header.stamp.toSec();
    EXPECT_EQ(p.left->header.frame_id, "stereo_left_optical_frame");
    EXPECT_EQ(p.right->header.frame_id, "stereo_right_optical_frame");
    EXPECT_EQ(p.left_info->header.stamp, p.left->header.stamp);
    const cv::Mat l = cv_bridge::toCvShare(p.left, "bgr8")->image;
    const cv::Mat r = cv_bridge::toCvShare(p.right, "bgr8")->image;
    std::string which;
    for (const auto& [name, images] : files) {
      if (cv::norm(l, images.first, cv::NORM_INF) == 0 && cv::norm(r, images.second, cv::NORM_INF) == 0) which = name;
    }
    EXPECT_FALSE(which.empty()) << "a published pair is not a pair of the folders";
    order.push_back(which);
    for (const CameraInfo::ConstPtr& info : {p.left_info, p.right_info}) {
      EXPECT_EQ(info->width, 640u);
      EXPECT_EQ(info->height, 480u);
      EXPECT_EQ(info->distortion_model, "plumb_bob");
      EXPECT_DOUBLE_EQ(info->K[0], 4.8760873413085938e+02);
      EXPECT_DOUBLE_EQ(info->K[2], 3.1811621093750000e+02);
      EXPECT_DOUBLE_EQ(info->K[4], 4.8760873413085938e+02);
      EXPECT_DOUBLE_EQ(info->K[5], 2.4944424438476562e+02);
      EXPECT_DOUBLE_EQ(info->P[0], 4.8760873413085938e+02);
    }
    EXPECT_DOUBLE_EQ(p.left_info->P[3], 0.0);
    EXPECT_LT(p.right_info->P[3], 0.0);  // -fx * baseline
  }
  // Played in name order and looped: consecutive pairs alternate.
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_NE(order[i], order[i - 1]);
  std::printf("RESULT stereo_folders pairs=%zu right_P03=%.6f baseline_m=%.6f\n", pairs.size(), pairs[0].right_info->P[3],
              -pairs[0].right_info->P[3] / pairs[0].right_info->P[0]);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stereo_probe");
  return RUN_ALL_TESTS();
}
