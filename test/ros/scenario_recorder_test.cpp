// record_scenario's recorder: the same scene, options and seed give a byte-identical bag, and the
// bag holds what a robot with a laser and a stereo head publishes, read back with rosbag.
#include "sar_slam/ros/scenario_recorder.h"
#include "sar_slam/ros/sim_messages.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <unistd.h>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

std::string TempBag(const std::string& name) {
  ros::Time::init();
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_scenario_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / (name + ".bag")).string();
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

ScenarioOptions Options(int seed) {
  ScenarioOptions o;
  o.sim.seed = seed;
  o.route = core::LoadRoute(test::SourcePath("config/scenes/routes/office_loop.yaml")).value();
  o.duration = 2.0;
  return o;
}

TEST(RecordScenario, SameSeedGivesAnIdenticalBag) {
  const core::SceneSpec scene = core::LoadScene(test::SourcePath("config/scenes/office_loop.yaml")).value();
  const std::string a = TempBag("a"), b = TempBag("b"), c = TempBag("c");
  const ScenarioSummary s = RecordScenario(scene, Options(7), a);
  RecordScenario(scene, Options(7), b);
  ScenarioOptions other = Options(8);
  other.sim.stereo_rate = 0.0;
  RecordScenario(scene, other, c);
  // 2 s at 10 Hz laser, 25 Hz odometry, 2 Hz stereo.
  EXPECT_EQ(s.scans, 20u);
  EXPECT_EQ(s.odometry, 50u);
  EXPECT_EQ(s.stereo_pairs, 4u);
  EXPECT_EQ(s.collisions, 0u);
  const std::string bytes_a = Bytes(a);
  ASSERT_GT(bytes_a.size(), 100000u);
  EXPECT_TRUE(bytes_a == Bytes(b)) << "two runs with seed 7 differ";
  EXPECT_FALSE(bytes_a == Bytes(c));
  EXPECT_EQ(std::hash<std::string>()(bytes_a), std::hash<std::string>()(Bytes(b)));
}

TEST(RecordScenario, BagHoldsScanOdomTfStereoAndGroundTruth) {
  const core::SceneSpec scene = core::LoadScene(test::SourcePath("config/scenes/collapsed_building.yaml")).value();
  const std::string path = TempBag("collapsed");
  ScenarioOptions o = Options(1);
  o.route = core::LoadRoute(test::SourcePath("config/scenes/routes/collapsed_building.yaml")).value();
  o.image_format = "png";
  RecordScenario(scene, o, path);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<std::string, int> counts;
  const core::StereoCameraOptions camera;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    ++counts[m.getTopic()];
    if (m.getTopic() == kStereoLeftCompressedTopic) {
      const auto image = m.instantiate<sensor_msgs::CompressedImage>();
      ASSERT_TRUE(image != nullptr);
      EXPECT_EQ(image->format, "bgr8; png compressed bgr8");
      std::string error;
      const auto raw = DecompressImage(*image, &error);
      ASSERT_TRUE(raw.has_value()) << error;
      EXPECT_EQ(raw->width, 640u);
      EXPECT_EQ(raw->height, 480u);
      EXPECT_EQ(raw->header.frame_id, kStereoLeftOpticalFrame);
    }
    if (m.getTopic() == kStereoRightCameraInfoTopic) {
      const auto info = m.instantiate<sensor_msgs::CameraInfo>();
      ASSERT_TRUE(info != nullptr);
      EXPECT_NEAR(info->P[3], -camera.focal() * 0.12, 1e-9);
      EXPECT_DOUBLE_EQ(info->K[2], 319.5);
    }
    if (m.getTopic() == "/tf_static") {
      const auto tf = m.instantiate<tf2_msgs::TFMessage>();
      ASSERT_EQ(tf->transforms.size(), 4u);
      const auto& optical = tf->transforms[2];
      EXPECT_EQ(optical.child_frame_id, kStereoLeftOpticalFrame);
      EXPECT_NEAR(optical.transform.translation.y, 0.06, 1e-12);
      // REP-103 optical frame: quaternion (-0.5, 0.5, -0.5, 0.5) up to sign.
      EXPECT_NEAR(std::abs(optical.transform.rotation.x), 0.5, 1e-12);
      EXPECT_NEAR(optical.transform.rotation.x * optical.transform.rotation.w, -0.25, 1e-12);
    }
    if (m.getTopic() == kGroundTruthObjectsTopic) {
      const auto markers = m.instantiate<visualization_msgs::MarkerArray>();
      ASSERT_EQ(markers->markers.size(), scene.objects.size());
      EXPECT_DOUBLE_EQ(markers->markers[1].pose.position.x, 10.0);
    }
    if (m.getTopic() == "/tf") {
      // Ground truth never enters tf: only odom -> base_link.
      for (const auto& t : m.instantiate<tf2_msgs::TFMessage>()->transforms) EXPECT_EQ(t.child_frame_id, "base_link");
    }
  }
  EXPECT_EQ(counts["/scan"], 20);
  EXPECT_EQ(counts["/ground_truth/odom"], 50);
  EXPECT_EQ(counts[kStereoRightCompressedTopic], 4);
  EXPECT_EQ(counts[kStereoLeftCameraInfoTopic], 4);
  EXPECT_EQ(counts[kGroundTruthObjectsTopic], 1);
}

TEST(RecordScenario, BadImageFormatIsRefused) {
  const core::SceneSpec scene = core::LoadScene(test::SourcePath("config/scenes/office_loop.yaml")).value();
  ScenarioOptions o = Options(1);
  o.image_format = "gif";
  EXPECT_THROW(RecordScenario(scene, o, TempBag("gif")), std::invalid_argument);
}

}  // namespace
}  // namespace sar_slam::ros_bridge

namespace sar_slam::ros_bridge {
namespace {

// The simulated robots carry their sensors where urdf/NAME.urdf puts them, so the frames
// robot_state_publisher publishes in sim.launch are the ones the simulator renders from.
TEST(RobotProfiles, SensorMountsAgreeWithTheUrdf) {
  for (const std::string name : {"pioneer3dx", "crawler"}) {
    const auto model = urdf::parseURDFFile(test::SourcePath("urdf/" + name + ".urdf"));
    ASSERT_NE(model, nullptr) << name;
    const core::RobotProfile p = core::RobotProfile::ByName(name).value();
    const auto origin = [&](const std::string& joint) { return model->getJoint(joint)->parent_to_joint_origin_transform.position; };
    EXPECT_NEAR(-origin("base_footprint_joint").z, p.base_height, 1e-12) << name;
    EXPECT_NEAR(origin("base_laser_joint").x, p.laser_mount.x, 1e-12) << name;
    EXPECT_NEAR(origin("base_laser_joint").z, p.laser_height - p.base_height, 1e-12) << name;
    EXPECT_NEAR(origin("stereo_joint").x, p.stereo_mount.x, 1e-12) << name;
    EXPECT_NEAR(origin("stereo_joint").z, p.stereo_height - p.base_height, 1e-12) << name;
    EXPECT_NEAR(origin("stereo_left_optical_joint").y, core::StereoCameraOptions().baseline / 2.0, 1e-12) << name;
  }
}

}  // namespace
}  // namespace sar_slam::ros_bridge
