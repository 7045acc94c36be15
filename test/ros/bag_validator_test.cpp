// bag_validate's checks on small bags written by hand, one defect each.
#include "sar_slam/ros/bag_validator.h"
#include "sar_slam/ros/bag_writer.h"
#include "sar_slam/ros/msg_conversion.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <filesystem>
#include <limits>
#include <unistd.h>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

std::string TempBag(const std::string& name) {
  ros::Time::init();
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_bag_validator_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / (name + ".bag")).string();
}

sensor_msgs::LaserScan Scan(double stamp, std::size_t beams = 3, const std::string& frame = "base_laser") {
  sensor_msgs::LaserScan scan;
  scan.header.stamp = ToRosTime(stamp);
  scan.header.frame_id = frame;
  scan.angle_min = -1.0f;
  scan.angle_increment = 1.0f;
  scan.angle_max = -1.0f + static_cast<float>(beams - 1);
  scan.range_min = 0.0f;
  scan.range_max = 10.0f;
  scan.ranges.assign(beams, 1.0f);
  return scan;
}

tf2_msgs::TFMessage Tf(double stamp, const std::string& parent, const std::string& child) {
  tf2_msgs::TFMessage message;
  message.transforms.push_back(ToRosTransformStamped(core::Pose2D(), stamp, parent, child));
  return message;
}

std::vector<std::string> Messages(const BagReport& report, Severity severity) {
  std::vector<std::string> messages;
  for (const Finding& finding : report.findings) {
    if (finding.severity == severity) messages.push_back((finding.topic.empty() ? "" : finding.topic + ": ") + finding.message);
  }
  return messages;
}

TEST(ValidateBag, AWriterBagIsClean) {
  const std::string path = TempBag("clean");
  {
    BagWriter writer(path);
    writer.SetLaserMount(core::Pose2D(0.1, 0.0, 0.0));
    for (int i = 1; i <= 4; ++i) {
      core::LaserScan scan;
      scan.stamp = i;
      scan.angle_min = -1.0f;
      scan.angle_increment = 1.0f;
      scan.range_max = 10.0f;
      scan.ranges = {1.0f, 2.0f, 3.0f};
      writer.WriteScan(scan);
      writer.WriteOdometry(i, core::Pose2D(0.1 * i, 0.0, 0.0));
    }
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(report.errors(), 0u) << FormatBagReport(report);
  EXPECT_EQ(report.warnings(), 0u) << FormatBagReport(report);
  ASSERT_EQ(report.topics.size(), 4u);  // /odom, /scan, /tf, /tf_static (sorted)
  const TopicSummary& scan = report.topics[1];
  EXPECT_EQ(scan.topic, "/scan");
  EXPECT_EQ(scan.type, "sensor_msgs/LaserScan");
  EXPECT_EQ(scan.messages, 4u);
  EXPECT_DOUBLE_EQ(scan.first_stamp, 1.0);
  EXPECT_DOUBLE_EQ(scan.last_stamp, 4.0);
  EXPECT_DOUBLE_EQ(scan.median_period, 1.0);
  EXPECT_DOUBLE_EQ(scan.max_gap, 1.0);
  EXPECT_EQ(scan.beams, std::optional<std::size_t>(3));
  EXPECT_EQ(scan.frame_id, "base_laser");
  EXPECT_EQ(report.parent, (std::map<std::string, std::string>{{"base_laser", "base_link"}, {"base_link", "odom"}}));
  EXPECT_NE(FormatBagReport(report).find("0 errors, 0 warnings"), std::string::npos);
}

TEST(ValidateBag, StampsThatRepeatOrGoBackwards) {
  const std::string path = TempBag("stamps");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    // Bag time in order, header stamps not: what a converter without checks would write.
    const double stamps[] = {1.0, 2.0, 2.0, 1.5, 3.0};
    for (int i = 0; i < 5; ++i) bag.write("/scan", ToRosTime(1.0 + i), Scan(stamps[i]));
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(Messages(report, Severity::kError),
            (std::vector<std::string>{"/scan: message 3: stamp 2.000000 repeats (previous 2.000000)",
                                      "/scan: message 4: stamp 1.500000 goes backwards (previous 2.000000)"}));
  EXPECT_EQ(report.topics[0].backwards, 1u);
  EXPECT_EQ(report.topics[0].duplicates, 1u);
}

TEST(ValidateBag, ScanGeometryAndHeaderProblems) {
  const std::string path = TempBag("geometry");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/scan", ToRosTime(1.0), Scan(1.0));
    bag.write("/scan", ToRosTime(2.0), Scan(2.0, 4));
    sensor_msgs::LaserScan bad = Scan(3.0);
    bad.range_min = 20.0f;
    bad.angle_max = 5.0f;
    bag.write("/scan", ToRosTime(3.0), bad);
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(Messages(report, Severity::kError),
            (std::vector<std::string>{
                "/scan: scan 2 (stamp 2.000000) has 4 beams from -1.000000 rad by 1.000000; the first scan had 3 from "
                "-1.000000 by 1.000000",
                "/scan: scan 3 (stamp 3.000000) has range_min >= range_max"}));
  EXPECT_EQ(Messages(report, Severity::kWarning),
            (std::vector<std::string>{
                "/scan: scan 3 (stamp 3.000000): angle_max 5.000000 differs from angle_min + (n-1) increment = 1.000000",
                "no nav_msgs/Odometry topic", "no tf in the bag: scans cannot be placed on the robot"}));
}

TEST(ValidateBag, TfTreeWithAMapFrameTwoParentsAndACycle) {
  const std::string path = TempBag("tf");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/tf", ToRosTime(1.0), Tf(1.0, "map", "odom"));
    bag.write("/tf", ToRosTime(1.0), Tf(1.0, "odom", "base_link"));
    bag.write("/tf", ToRosTime(1.1), Tf(1.0, "odom", "base_link"));  // repeated stamp on the pair
    bag.write("/tf", ToRosTime(1.2), Tf(1.2, "base_link", "base_laser"));
    bag.write("/tf", ToRosTime(1.3), Tf(1.3, "odom", "base_laser"));
    bag.write("/tf", ToRosTime(1.4), Tf(1.4, "a", "b"));
    bag.write("/tf", ToRosTime(1.5), Tf(1.5, "b", "a"));
    bag.write("/scan", ToRosTime(1.5), Scan(1.5));
  }
  const BagReport report = ValidateBag(path);
  const std::vector<std::string> errors = Messages(report, Severity::kError);
  EXPECT_EQ(errors, (std::vector<std::string>{
                        "/tf: tf holds the 'map' frame (map -> odom): a mapping input must not carry the correction "
                        "SLAM is to produce",
                        "/tf: odom -> base_link at 1.000000 repeats (previous 1.000000)",
                        "/tf: frame 'base_laser' has two parents: 'base_link' and 'odom'",
                        "tf has a cycle through 'a'", "tf has a cycle through 'b'"}));
  BagValidateOptions localization;
  localization.allow_map_frame = true;
  EXPECT_EQ(ValidateBag(path, localization).errors(), 4u);
}

TEST(ValidateBag, ScanFrameOutsideTheTfTreeAndGaps) {
  const std::string path = TempBag("frames");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/tf", ToRosTime(1.0), Tf(1.0, "odom", "base_link"));
    for (int i = 1; i <= 10; ++i) bag.write("/scan", ToRosTime(i), Scan(i, 3, "/laser"));
    bag.write("/scan", ToRosTime(16.5), Scan(16.5, 3, "/laser"));  // 6.5 median periods after the last
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(Messages(report, Severity::kError),
            (std::vector<std::string>{"/scan: scan frame '/laser' has no tf path to the odometry frame 'odom'"}));
  EXPECT_EQ(Messages(report, Severity::kWarning),
            (std::vector<std::string>{
                "/scan: frame_id '/laser' starts with '/', which tf2 refuses",
                "/scan: 1 gap(s) longer than 5.000000 s (5 x the median period 1.000000 s); the longest is 6.500000 "
                "s, ending at 16.500000",
                "no nav_msgs/Odometry topic",
                "odom -> base_link ends at 1.000000, 15.500000 s before the last scan: the scans after it have no "
                "odometry and are dropped"}));
}

// What made the mappers drop scans without bag_validate saying a word (a review's bags): NaN in a
// transform, one message thrown a kilometre, and odometry that starts after the first scan.
TEST(ValidateBag, NonFiniteTransformsJumpsAndOdometryThatMissesScans) {
  const std::string path = TempBag("odometry");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/tf_static", ToRosTime(1.0), Tf(1.0, "base_link", "base_laser"));
    for (int i = 0; i <= 10; ++i) bag.write("/scan", ToRosTime(1.0 + i), Scan(1.0 + i, 3, "base_laser"));
    for (int i = 0; i <= 20; ++i) {
      const double stamp = 3.0 + 0.5 * i;  // from 3 s: the scans at 1 and 2 s have none
      tf2_msgs::TFMessage tf = Tf(stamp, "odom", "base_link");
      tf.transforms[0].transform.translation.x = 0.05 * i + (i == 8 ? 1000.0 : 0.0);
      if (i == 12) tf.transforms[0].transform.rotation.w = std::numeric_limits<double>::quiet_NaN();
      bag.write("/tf", ToRosTime(stamp), tf);
    }
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(Messages(report, Severity::kError),
            (std::vector<std::string>{"/tf: odom -> base_link at 9.000000 is not finite (NaN or inf): tf2 refuses it, "
                                      "and a scan there has no pose"}));
  EXPECT_EQ(Messages(report, Severity::kWarning),
            (std::vector<std::string>{
                "/tf: odom -> base_link jumps 1000.05 m at 7.000000 (from 6.500000): the mappers drop the scans there as "
                "odometry_jump",
                "/tf: odom -> base_link jumps 999.95 m at 7.500000 (from 7.000000): the mappers drop the scans there as "
                "odometry_jump",
                "no nav_msgs/Odometry topic",
                "odom -> base_link starts at 3.000000, 2.000000 s after the first scan: the scans before it have no "
                "odometry and are dropped"}));
}

TEST(ValidateBag, NoScanAndNoFile) {
  const std::string path = TempBag("empty");
  {
    BagWriter writer(path);
    writer.WriteOdometry(1.0, core::Pose2D());
  }
  const BagReport report = ValidateBag(path);
  EXPECT_EQ(Messages(report, Severity::kError),
            (std::vector<std::string>{"no sensor_msgs/LaserScan topic: nothing to map with"}));
  EXPECT_THROW(ValidateBag("/nonexistent/x.bag"), BagValidateError);
}

}  // namespace
}  // namespace sar_slam::ros_bridge
