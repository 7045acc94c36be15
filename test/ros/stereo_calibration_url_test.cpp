// Calibration files through camera_calibration_parsers, the parser camera_info_manager uses: the
// shared rtabmap_rect YAMLs (OpenCV-written, "%YAML:1.0"), the YAML stereo_calibrate writes, and
// the refusals of bad URLs.
#include "sar_slam/core/calib/stereo_calibration.h"
#include "sar_slam/ros/stereo_driver.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

namespace sar_slam::ros_bridge {
namespace {

TEST(CalibrationUrl, ReadsTheRtabmapCalibration) {
  SAR_SLAM_REQUIRE_DATASET(right, "stereo/rtabmap_rect/right.yaml");
  const core::Result<sensor_msgs::CameraInfo> info = ReadCalibrationUrl("file://" + right);
  ASSERT_TRUE(info.ok()) << info.error();
  EXPECT_EQ(info.value().width, 640u);
  EXPECT_DOUBLE_EQ(info.value().K[0], 4.8760873413085938e+02);
  EXPECT_DOUBLE_EQ(info.value().P[3], -5.8362700032946350e+01);
}

TEST(CalibrationUrl, ReadsWhatStereoCalibrateWrites) {
  core::calib::CameraCalibration camera;
  camera.camera_matrix = (cv::Mat_<double>(3, 3) << 800.5, 0, 512.25, 0, 801.0, 384.125, 0, 0, 1);
  camera.distortion = (cv::Mat_<double>(1, 5) << -0.25, 0.125, 0.001, -0.002, 0.0);
  camera.rectification = cv::Mat::eye(3, 3, CV_64F);
  camera.projection = (cv::Mat_<double>(3, 4) << 790.0, 0, 500.0, -79.0, 0, 790.0, 380.0, 0, 0, 0, 1, 0);
  const std::string path = "/tmp/sar_slam_calibration_url_test_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << core::calib::CameraInfoYaml("right", cv::Size(1024, 768), camera);
  const core::Result<sensor_msgs::CameraInfo> info = ReadCalibrationUrl("file://" + path);
  ::unlink(path.c_str());
  ASSERT_TRUE(info.ok()) << info.error();
  EXPECT_EQ(info.value().width, 1024u);
  EXPECT_EQ(info.value().height, 768u);
  EXPECT_DOUBLE_EQ(info.value().K[2], 512.25);
  EXPECT_DOUBLE_EQ(info.value().K[5], 384.125);
  ASSERT_EQ(info.value().D.size(), 5u);
  EXPECT_DOUBLE_EQ(info.value().D[0], -0.25);
  EXPECT_DOUBLE_EQ(info.value().P[3], -79.0);
}

TEST(CalibrationUrl, BadUrlsSayWhatToFix) {
  EXPECT_NE(ReadCalibrationUrl("").error().find("is not file:///path.yaml"), std::string::npos);
  EXPECT_NE(ReadCalibrationUrl("package://sar_slam/x.yaml").error().find("is not file:///path.yaml"), std::string::npos);
  EXPECT_EQ(ReadCalibrationUrl("file:///nonexistent/left.yaml").error(),
            "calibration file /nonexistent/left.yaml does not exist or is unreadable");
  const std::string path = "/tmp/sar_slam_calibration_garbage_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "this: [is, not\n";
  EXPECT_NE(ReadCalibrationUrl("file://" + path).error().find("is not a camera_info YAML"), std::string::npos);
  ::unlink(path.c_str());
}

}  // namespace
}  // namespace sar_slam::ros_bridge
