// BagScanReader, the bag input offline_mapper and dpslam_scaling share: odometry interpolated at the
// scan stamps, the mount from /tf_static, a limit on the scans used, and refused scans counted.
// (Every drop reason is exercised through offline_mapper in offline_mapper_test.cpp.)
#include "sar_slam/ros/bag_scan_reader.h"

#include "sar_slam/ros/msg_conversion.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <vector>
#include <unistd.h>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

geometry_msgs::TransformStamped Tf(double stamp, const std::string& parent, const std::string& child, double x) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(stamp);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = ToRosTransform(core::Pose2D(x, 0.0, 0.0));
  return t;
}

// Beams from -1 to 1 rad, 0.2 rad apart, in base_laser.
sensor_msgs::LaserScan ElevenBeamScan(double stamp, const std::vector<float>& ranges) {
  sensor_msgs::LaserScan scan;
  scan.header.stamp = ros::Time(stamp);
  scan.header.frame_id = "base_laser";
  scan.angle_min = -1.0f;
  scan.angle_increment = 0.2f;
  scan.angle_max = 1.0f;
  scan.range_min = 0.1f;
  scan.range_max = 5.0f;
  scan.ranges = ranges;
  return scan;
}

class BagScanReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    dir_ = fs::temp_directory_path() / ("sar_slam_bag_scan_reader_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    bag_path_ = (dir_ / "scans.bag").string();
    rosbag::Bag bag(bag_path_, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(Tf(1.0, "base_link", "base_laser", 0.1));
    bag.write("/tf_static", ros::Time(1.0), statics);
    for (int i = 0; i <= 10; ++i) {  // odometry x = 0.1 m/s * (t - 1), from 1 s to 6 s
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Tf(1.0 + 0.5 * i, "odom", "base_link", 0.05 * i));
      bag.write("/tf", ros::Time(1.0 + 0.5 * i), tf);
    }
    for (int i = 0; i < 6; ++i) {  // scans at 1.25, 2.0, 2.75, ... s
      const sensor_msgs::LaserScan scan = ElevenBeamScan(1.25 + 0.75 * i, std::vector<float>(11, 2.0f));
      bag.write("/scan", scan.header.stamp, scan);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string bag_path_;
};

TEST_F(BagScanReaderTest, InterpolatesOdometryAndStopsAfterTheScansAsked) {
  BagScanReader reader;
  ASSERT_TRUE(reader.Open({bag_path_, "", "", ""}).ok());
  EXPECT_EQ(reader.scan_messages(), 6u);
  EXPECT_EQ(reader.counts().tf_messages, 12u);
  std::vector<core::ScanInput> inputs;
  const core::Status status = reader.ForEach(
      [&inputs](core::ScanInput& input) {
        inputs.push_back(input);
        return true;
      },
      4);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(inputs.size(), 4u);
  EXPECT_EQ(reader.counts().scans_read, 4u);
  EXPECT_EQ(reader.counts().scans_used, 4u);
  EXPECT_TRUE(reader.counts().dropped.empty());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const double stamp = 1.25 + 0.75 * static_cast<double>(i);
    EXPECT_NEAR(inputs[i].scan.stamp, stamp, 1e-9);
    EXPECT_NEAR(inputs[i].odom_pose.x, 0.1 * (stamp - 1.0), 1e-9) << "scan " << i;
    EXPECT_NEAR(inputs[i].laser_mount.x, 0.1, 1e-12);
    EXPECT_EQ(inputs[i].scan.ranges.size(), 11u);
  }
}

TEST_F(BagScanReaderTest, CountsRefusedScansAndReportsProgress) {
  BagScanReader reader;
  ASSERT_TRUE(reader.Open({bag_path_, "", "", ""}).ok());
  std::size_t calls = 0, last_read = 0;
  const core::Status status = reader.ForEach([&calls](core::ScanInput&) { return ++calls % 2 == 0; }, 0,
                                             [&last_read](std::size_t n) { last_read = n; });
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(calls, 6u);
  EXPECT_EQ(last_read, 6u);
  EXPECT_EQ(reader.counts().scans_used, 3u);
  EXPECT_EQ(reader.counts().dropped, (std::map<std::string, std::size_t>{{"rejected_by_pipeline", 3}}));
}

TEST_F(BagScanReaderTest, ReportsUnreadableBagsAndWrongTopics) {
  BagScanReader missing;
  const core::Status no_bag = missing.Open({(dir_ / "absent.bag").string(), "", "", ""});
  ASSERT_FALSE(no_bag.ok());
  EXPECT_NE(no_bag.message().find("cannot read bag"), std::string::npos) << no_bag.message();
  EXPECT_FALSE(missing.ForEach([](core::ScanInput&) { return true; }).ok());
  BagScanReader wrong_topic;
  const core::Status no_scans = wrong_topic.Open({bag_path_, "/laser", "", ""});
  ASSERT_FALSE(no_scans.ok());
  EXPECT_NE(no_scans.message().find("no messages on /laser"), std::string::npos) << no_scans.message();
}

// A bag like the fixture's, the laser rolled by `roll` rad about its x axis on base_link, and beam i
// reading ranges[i].
void WriteRolledLaserBag(const std::string& path, double roll, const std::vector<float>& ranges) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  tf2_msgs::TFMessage statics;
  geometry_msgs::TransformStamped mount = Tf(1.0, "base_link", "base_laser", 0.1);
  mount.transform.rotation.x = std::sin(roll / 2);
  mount.transform.rotation.y = 0.0;
  mount.transform.rotation.z = 0.0;
  mount.transform.rotation.w = std::cos(roll / 2);
  statics.transforms.push_back(mount);
  bag.write("/tf_static", ros::Time(1.0), statics);
  for (int i = 0; i <= 4; ++i) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(Tf(1.0 + 0.5 * i, "odom", "base_link", 0.05 * i));
    bag.write("/tf", ros::Time(1.0 + 0.5 * i), tf);
  }
  for (int i = 0; i < 3; ++i) {
    const sensor_msgs::LaserScan scan = ElevenBeamScan(1.25 + 0.5 * i, ranges);
    bag.write("/scan", scan.header.stamp, scan);
  }
}

std::vector<core::ScanInput> ReadAll(const std::string& path, BagScanReader* reader) {
  std::vector<core::ScanInput> inputs;
  EXPECT_TRUE(reader->Open({path, "", "", ""}).ok());
  EXPECT_TRUE(reader->ForEach([&inputs](core::ScanInput& input) {
    inputs.push_back(input);
    return true;
  }).ok());
  return inputs;
}

// One corrupt odometry message 1 km off (at 3 s, between the scans at 2.75 and 3.5 s): the two
// scans whose odometry it reaches are dropped as jumps, and the odometry goes on from the last scan
// used, so the rest of the run keeps its steps instead of landing a kilometre away (or growing a
// grid until memory runs out, as it did before the check).
TEST_F(BagScanReaderTest, AnOdometryJumpIsDroppedAndTheOdometryContinued) {
  const std::string path = (dir_ / "jump.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(Tf(1.0, "base_link", "base_laser", 0.1));
    bag.write("/tf_static", ros::Time(1.0), statics);
    for (int i = 0; i <= 10; ++i) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Tf(1.0 + 0.5 * i, "odom", "base_link", 0.05 * i + (i == 4 ? 1000.0 : 0.0)));
      bag.write("/tf", ros::Time(1.0 + 0.5 * i), tf);
    }
    for (int i = 0; i < 6; ++i) {
      const sensor_msgs::LaserScan scan = ElevenBeamScan(1.25 + 0.75 * i, std::vector<float>(11, 2.0f));
      bag.write("/scan", scan.header.stamp, scan);
    }
  }
  BagScanReader reader;
  const std::vector<core::ScanInput> inputs = ReadAll(path, &reader);
  EXPECT_EQ(reader.counts().dropped, (std::map<std::string, std::size_t>{{"odometry_jump", 2}}));
  ASSERT_EQ(inputs.size(), 4u);
  // Measured odometry 0.025, 0.1, (500.2, 0.25 dropped), 0.325, 0.4: the motion of the two
  // dropped scans' interval, 0.15 m, is lost; every other step is the robot's own.
  const std::vector<double> expected = {0.025, 0.1, 0.175, 0.25};
  for (std::size_t i = 0; i < inputs.size(); ++i) EXPECT_NEAR(inputs[i].odom_pose.x, expected[i], 1e-9) << "scan " << i;
  EXPECT_NEAR(inputs.back().odom_correction.x, -0.15, 1e-9);
  EXPECT_NEAR(inputs.front().odom_correction.x, 0.0, 1e-12);
}

// A laser mounted upside down sweeps its beams the other way seen from above: its scans are
// mirrored, so the same wall seen by it (ranges in the opposite order) lands where the level
// laser's does. A laser whose plane is tilted beyond kMaxLaserTiltRadians is refused.
TEST_F(BagScanReaderTest, AnUpsideDownLaserIsMirroredAndATiltedOneRefused) {
  std::vector<float> ranges(11);
  for (std::size_t i = 0; i < ranges.size(); ++i) ranges[i] = 1.0f + 0.1f * static_cast<float>(i);
  const std::vector<float> reversed(ranges.rbegin(), ranges.rend());
  const std::string level = (dir_ / "level.bag").string(), upside_down = (dir_ / "upside_down.bag").string(),
                    slight = (dir_ / "slight.bag").string(), tilted = (dir_ / "tilted.bag").string();
  WriteRolledLaserBag(level, 0.0, ranges);
  WriteRolledLaserBag(upside_down, M_PI, reversed);
  WriteRolledLaserBag(slight, 0.03, ranges);  // 1.7 deg: within the tolerance
  WriteRolledLaserBag(tilted, 0.5, ranges);   // 29 deg

  BagScanReader a, b, c, d;
  const std::vector<core::ScanInput> seen_level = ReadAll(level, &a), seen_upside_down = ReadAll(upside_down, &b);
  ASSERT_EQ(seen_level.size(), 3u);
  ASSERT_EQ(seen_upside_down.size(), 3u);
  EXPECT_FLOAT_EQ(seen_upside_down[0].scan.angle_min, 1.0f);
  EXPECT_FLOAT_EQ(seen_upside_down[0].scan.angle_increment, -0.2f);
  EXPECT_NEAR(seen_upside_down[0].laser_mount.theta, 0.0, 1e-12);  // its x axis still points ahead
  const std::vector<core::Beam> beams_level = core::ScanToBeams(seen_level[0].scan, seen_level[0].laser_mount);
  const std::vector<core::Beam> beams_upside_down =
      core::ScanToBeams(seen_upside_down[0].scan, seen_upside_down[0].laser_mount);
  ASSERT_EQ(beams_level.size(), 11u);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_NEAR((beams_upside_down[i].end - beams_level[10 - i].end).norm(), 0.0, 1e-6) << "beam " << i;
  }
  EXPECT_EQ(ReadAll(slight, &c).size(), 3u);
  EXPECT_TRUE(ReadAll(tilted, &d).empty());
  EXPECT_EQ(d.counts().dropped, (std::map<std::string, std::size_t>{{"laser_plane_tilted", 3}}));
}

}  // namespace
}  // namespace sar_slam::ros_bridge
