// BagWriter and the dataset conversion policy, read back with rosbag.
#include "sar_slam/ros/bag_writer.h"
#include "sar_slam/ros/dataset_conversion.h"
#include "sar_slam/ros/msg_conversion.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <unistd.h>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;
using test::IsNearly;

constexpr float kInf = std::numeric_limits<float>::infinity();

std::string TempBag(const std::string& name) {
  ros::Time::init();
  const fs::path dir = fs::temp_directory_path() / ("sar_slam_bag_writer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / (name + ".bag")).string();
}

// Every message of the bag in bag order: topic, bag time, and the message instances.
std::vector<rosbag::MessageInstance> ReadAll(rosbag::Bag& bag) {
  rosbag::View view(bag);
  return std::vector<rosbag::MessageInstance>(view.begin(), view.end());
}

core::Pose2D PoseOf(const geometry_msgs::Transform& transform) {
  const std::optional<core::Pose2D> pose = FromRosTransform(transform);
  return pose ? *pose : core::Pose2D(NAN, NAN, NAN);
}

core::LaserScan ThreeBeamScan(double stamp) {
  core::LaserScan scan;
  scan.stamp = stamp;
  scan.angle_min = static_cast<float>(-M_PI / 2.0);
  scan.angle_increment = static_cast<float>(M_PI / 2.0);
  scan.range_max = 81.83f;
  scan.ranges = {1.0f, kInf, 2.5f};
  return scan;
}

TEST(BagWriter, WritesEveryStreamWithFramesStampsAndALatchedMount) {
  const std::string path = TempBag("streams");
  const core::Pose2D first(1.0, 2.0, 0.5);
  const core::Pose2D second = first * core::Pose2D(0.5, 0.0, 0.25);
  {
    BagWriter writer(path);
    writer.SetLaserMount(core::Pose2D(0.78, 0.0, 0.0));
    EXPECT_EQ(writer.WriteOdometry(10.5, first), WriteResult::kWritten);
    EXPECT_EQ(writer.WriteScan(ThreeBeamScan(10.5)), WriteResult::kWritten);
    EXPECT_EQ(writer.WriteOdometry(11.0, second), WriteResult::kWritten);
    EXPECT_EQ(writer.WriteGroundTruth(10.75, core::Pose2D(5.0, 6.0, -1.0)), WriteResult::kWritten);
    EXPECT_THROW(writer.SetLaserMount(core::Pose2D()), BagWriterError);  // too late: already written
    writer.Close();
    EXPECT_THROW(writer.WriteScan(ThreeBeamScan(12.0)), BagWriterError);
    EXPECT_EQ(writer.stats().at("/odom").written, 2u);
    EXPECT_DOUBLE_EQ(writer.stats().at("/odom").first_stamp, 10.5);
    EXPECT_DOUBLE_EQ(writer.stats().at("/odom").last_stamp, 11.0);
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  const std::vector<rosbag::MessageInstance> messages = ReadAll(bag);
  ASSERT_EQ(messages.size(), 1u + 2u + 1u + 2u + 1u);  // tf_static, 2 tf, scan, 2 odom, truth

  // The mount is latched, at the first stamp of the bag (rosbag orders equal times arbitrarily).
  const auto statics = std::find_if(messages.begin(), messages.end(),
                                    [](const rosbag::MessageInstance& m) { return m.getTopic() == "/tf_static"; });
  ASSERT_NE(statics, messages.end());
  EXPECT_EQ(statics->getTime(), ros::Time(10u, 500000000u));
  EXPECT_EQ(statics->getTime(), messages.front().getTime());
  ASSERT_TRUE(statics->getConnectionHeader());
  EXPECT_EQ(statics->getConnectionHeader()->at("latching"), "1");
  const auto mount = statics->instantiate<tf2_msgs::TFMessage>();
  ASSERT_TRUE(mount);
  ASSERT_EQ(mount->transforms.size(), 1u);
  EXPECT_EQ(mount->transforms[0].header.frame_id, "base_link");
  EXPECT_EQ(mount->transforms[0].child_frame_id, "base_laser");
  EXPECT_TRUE(IsNearly(PoseOf(mount->transforms[0].transform), core::Pose2D(0.78, 0.0, 0.0), 1e-15));

  std::vector<sensor_msgs::LaserScan> scans;
  std::vector<nav_msgs::Odometry> odometry;
  std::vector<nav_msgs::Odometry> truth;
  std::vector<geometry_msgs::TransformStamped> tf;
  for (const rosbag::MessageInstance& message : messages) {
    if (message.getTopic() == "/scan") scans.push_back(*message.instantiate<sensor_msgs::LaserScan>());
    if (message.getTopic() == "/odom") odometry.push_back(*message.instantiate<nav_msgs::Odometry>());
    if (message.getTopic() == "/ground_truth/odom") truth.push_back(*message.instantiate<nav_msgs::Odometry>());
    if (message.getTopic() == "/tf") {
      const auto tf_message = message.instantiate<tf2_msgs::TFMessage>();
      ASSERT_EQ(tf_message->transforms.size(), 1u);
      tf.push_back(tf_message->transforms[0]);
      EXPECT_EQ(message.getTime(), tf.back().header.stamp);  // bag time = header stamp
    }
  }
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].header.frame_id, "base_laser");
  EXPECT_EQ(scans[0].header.stamp, ros::Time(10u, 500000000u));
  EXPECT_EQ(scans[0].ranges, (std::vector<float>{1.0f, kInf, 2.5f}));
  EXPECT_FLOAT_EQ(scans[0].angle_max, static_cast<float>(M_PI / 2.0));
  EXPECT_EQ(scans[0].range_max, 81.83f);

  ASSERT_EQ(tf.size(), 2u);
  EXPECT_EQ(tf[0].header.frame_id, "odom");
  EXPECT_EQ(tf[0].child_frame_id, "base_link");
  EXPECT_EQ(tf[1].header.stamp, ros::Time(11u, 0u));
  EXPECT_TRUE(IsNearly(PoseOf(tf[0].transform), first, 1e-15));
  EXPECT_TRUE(IsNearly(PoseOf(tf[1].transform), second, 1e-15));

  ASSERT_EQ(odometry.size(), 2u);
  EXPECT_EQ(odometry[1].header.frame_id, "odom");
  EXPECT_EQ(odometry[1].child_frame_id, "base_link");
  // 0.5 m ahead and 0.25 rad in 0.5 s: 1 m/s and 0.5 rad/s in base_link; the first has no past.
  EXPECT_NEAR(odometry[1].twist.twist.linear.x, 1.0, 1e-12);
  EXPECT_NEAR(odometry[1].twist.twist.linear.y, 0.0, 1e-12);
  EXPECT_NEAR(odometry[1].twist.twist.angular.z, 0.5, 1e-12);
  EXPECT_EQ(odometry[0].twist.twist.linear.x, 0.0);

  ASSERT_EQ(truth.size(), 1u);
  EXPECT_EQ(truth[0].header.frame_id, "world");
  EXPECT_EQ(truth[0].child_frame_id, "base_link");
  EXPECT_EQ(truth[0].header.stamp, ros::Time(10u, 750000000u));
}

TEST(BagWriter, RefusesStampsThatAreNotStrictlyIncreasingPerTopic) {
  const std::string path = TempBag("stamps");
  BagWriter writer(path);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(2.0)), WriteResult::kWritten);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(2.0)), WriteResult::kDuplicate);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(1.5)), WriteResult::kBackwards);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(0.0)), WriteResult::kBadStamp);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(-1.0)), WriteResult::kBadStamp);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(std::nan(""))), WriteResult::kBadStamp);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(5e9)), WriteResult::kBadStamp);  // beyond ros::Time
  // A stamp one nanosecond later is new; one that rounds to the same nanosecond is not.
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(2.000000001)), WriteResult::kWritten);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(2.0000000012)), WriteResult::kDuplicate);
  // Topics are independent: odometry may start before the last scan.
  EXPECT_EQ(writer.WriteOdometry(1.0, core::Pose2D()), WriteResult::kWritten);
  EXPECT_EQ(writer.WriteScan(ThreeBeamScan(3.0), "/scan_rear"), WriteResult::kWritten);
  const TopicStats& scan = writer.stats().at("/scan");
  EXPECT_EQ(scan.written, 2u);
  EXPECT_EQ(scan.refused.at(WriteResult::kDuplicate), 2u);
  EXPECT_EQ(scan.refused.at(WriteResult::kBackwards), 1u);
  EXPECT_EQ(scan.refused.at(WriteResult::kBadStamp), 4u);
  EXPECT_STREQ(WriteResultName(WriteResult::kBackwards), "stamp goes backwards");
  writer.Close();
}

TEST(BagWriter, ValidatesOptionsAndPaths) {
  BagWriterOptions options;
  options.laser_frame = "";
  EXPECT_EQ(options.Validate(), "laser_frame must not be empty");
  options = BagWriterOptions();
  options.odom_topic = options.scan_topic;
  EXPECT_FALSE(options.Validate().empty());
  EXPECT_THROW(BagWriter(TempBag("bad"), options), BagWriterError);
  EXPECT_THROW(BagWriter("/nonexistent/dir/x.bag"), BagWriterError);
  BagWriter writer(TempBag("statics"));
  EXPECT_THROW(writer.AddStaticTransform("base_link", "base_link", core::Pose2D()), BagWriterError);
}

TEST(BagWriter, ABagOfStaticTransformsOnlyStillHoldsThem) {
  const std::string path = TempBag("static_only");
  {
    BagWriter writer(path);
    writer.SetLaserMount(core::Pose2D(0.1, 0.0, 0.0));
  }  // the destructor closes
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  const std::vector<rosbag::MessageInstance> messages = ReadAll(bag);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].getTopic(), "/tf_static");
}

// ---- conversion policy ------------------------------------------------------------------------------

core::CarmenLog ReadText(const std::string& text) {
  std::istringstream in(text);
  return core::ReadCarmenLog(in);
}

TEST(ConvertCarmenLog, OdomLinesWhenLasersCarryNoOdometry) {
  // RAWLASER lines carry no poses, so the ODOM lines are the odometry.
  const core::CarmenLog log = ReadText(
      "PARAM robot_frontlaser_offset 0.25\n"
      "PARAM robot_rearlaser_offset 0.5\n"
      "ODOM 0 0 0 0.1 0.2 0 1.0 h 1.0\n"                                   // written
      "ODOM 0.1 0 0 0.1 0 0 0 h 0\n"                                       // zero stamp
      "RAWLASER1 0 -1.5 3 1.5 8 0.01 0 3 1 2 3 0 1.05 h 1.05\n"            // /scan
      "ODOM 0.2 0 0 0.1 0 0 1.1 h 1.1\n"                                   // written
      "ODOM 0.2 0 0 0.1 0 0 1.1 h 1.1\n"                                   // duplicate
      "ODOM 0.15 0 0 0.1 0 0 1.05 h 1.05\n"                                // backwards
      "RAWLASER2 0 -1.5 3 1.5 8 0.01 0 3 1 2 3 0 1.1 h 1.1\n"              // /scan_rear
      "RAWLASER1 0 -1.5 3 1.5 8 0.01 0 2 1 2 0 1.2 h 1.2\n"                // 2 beams: geometry changed
      "RAWLASER1 0 -1.5 3 1.5 8 0.01 0 3 1 2 3 0 1.0 h 1.0\n"              // backwards
      "RAWLASER3 0 -1.5 3 1.5 8 0.01 0 3 1 2 3 0 1.3 h 1.3\n"              // no mount
      "TRUEPOS 5 6 0.5 0 0 0 1.1 h 1.1\n");
  ASSERT_TRUE(log.summary.skipped.issues().empty()) << log.summary.skipped.issues()[0].message;
  const std::string path = TempBag("odom_lines");
  ConversionReport report;
  {
    BagWriter writer(path);
    report = ConvertCarmenLog(log, writer);
    writer.Close();
  }
  EXPECT_EQ(report.odometry_source, "ODOM lines");
  EXPECT_EQ(report.scans_written, 2u);
  EXPECT_EQ(report.odometry_written, 2u);
  EXPECT_EQ(report.ground_truth_written, 1u);
  EXPECT_EQ(report.skipped_odometry.at("zero stamp"), 1u);
  EXPECT_EQ(report.skipped_odometry.at("duplicate stamp"), 1u);
  EXPECT_EQ(report.skipped_odometry.at("stamp goes backwards"), 1u);
  ASSERT_EQ(report.skipped_scan_lines.size(), 3u);
  EXPECT_EQ(report.skipped_scan_lines[0].line, 10u);
  EXPECT_EQ(report.skipped_scan_lines[0].reason, "beam count or angles differ from the first scan of the topic");
  EXPECT_EQ(report.skipped_scan_lines[1].line, 11u);
  EXPECT_EQ(report.skipped_scan_lines[1].reason, "stamp goes backwards");
  EXPECT_EQ(report.skipped_scan_lines[2].reason, "laser 3 has no mount in CARMEN's parameters");

  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<std::string, core::Pose2D> mounts;
  std::vector<std::string> scan_topics;
  std::vector<double> odometry_twist;
  for (const rosbag::MessageInstance& message : ReadAll(bag)) {
    if (message.getTopic() == "/tf_static") {
      const auto tf_message = message.instantiate<tf2_msgs::TFMessage>();  // keeps the message alive
      for (const auto& transform : tf_message->transforms) {
        mounts[transform.child_frame_id] = PoseOf(transform.transform);
        EXPECT_EQ(transform.header.frame_id, "base_link");
      }
    }
    if (message.getDataType() == "sensor_msgs/LaserScan") {
      scan_topics.push_back(message.getTopic() + " " + message.instantiate<sensor_msgs::LaserScan>()->header.frame_id);
    }
    if (message.getTopic() == "/odom") {
      const auto odometry = message.instantiate<nav_msgs::Odometry>();
      odometry_twist.push_back(odometry->twist.twist.linear.x);
      odometry_twist.push_back(odometry->twist.twist.angular.z);
    }
  }
  EXPECT_TRUE(IsNearly(mounts.at("base_laser"), core::Pose2D(0.25, 0.0, 0.0), 1e-15));
  EXPECT_TRUE(IsNearly(mounts.at("base_laser_rear"), core::Pose2D(-0.5, 0.0, M_PI), 1e-15));
  EXPECT_EQ(scan_topics, (std::vector<std::string>{"/scan base_laser", "/scan_rear base_laser_rear"}));
  // ODOM's own tv and rv are the twist.
  EXPECT_EQ(odometry_twist, (std::vector<double>{0.1, 0.2, 0.1, 0.0}));
}

TEST(ConvertCarmenLog, LaserOdometryWinsOverOdomLines) {
  const core::CarmenLog log = ReadText(
      "ODOM 9 9 0 0 0 0 0.5 h 0.5\n"
      "FLASER 2 1 2 1 2 0.1 1 2 0.1 1.0 h 1.0\n"
      "ODOM 1 2 0.1 0 0 0 0 h 0\n"
      "ODOM 9 9 0 0 0 0 0.25 h 0.25\n"
      "FLASER 2 1 2 3 4 0.2 3 4 0.2 2.0 h 2.0\n");
  const std::string path = TempBag("laser_odometry");
  ConversionReport report;
  {
    BagWriter writer(path);
    report = ConvertCarmenLog(log, writer);
  }
  EXPECT_EQ(report.odometry_source, "FLASER odometry fields");
  EXPECT_EQ(report.odometry_written, 2u);
  ASSERT_EQ(report.notes.size(), 2u);
  EXPECT_EQ(report.notes[0], "no PARAM robot_frontlaser_offset: the laser is taken at the base origin");
  EXPECT_EQ(report.notes[1],
            "3 ODOM lines not used (1 zero-stamped, 0 duplicate, 1 backwards stamps): the laser lines carry their own "
            "odometry");
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<core::Pose2D> poses;
  for (const rosbag::MessageInstance& message : ReadAll(bag)) {
    if (message.getTopic() == "/tf") poses.push_back(PoseOf(message.instantiate<tf2_msgs::TFMessage>()->transforms[0].transform));
  }
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_TRUE(IsNearly(poses[0], core::Pose2D(1.0, 2.0, 0.1), 1e-15));
  EXPECT_TRUE(IsNearly(poses[1], core::Pose2D(3.0, 4.0, 0.2), 1e-15));
}

}  // namespace
}  // namespace sar_slam::ros_bridge
