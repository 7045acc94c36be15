// offline_mapper on a bag with every kind of bad input: each bad scan is dropped and counted under
// its reason, the good ones are mapped, and the outputs are written.
#include "sar_slam/core/io/tum.h"
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/offline_mapper.h"

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {
namespace {

namespace fs = std::filesystem;

sensor_msgs::LaserScan Scan(double stamp, std::size_t beams, const std::string& frame = "base_laser") {
  sensor_msgs::LaserScan scan;
  scan.header.stamp = ros::Time(stamp);
  scan.header.frame_id = frame;
  scan.angle_min = -1.0f;
  scan.angle_increment = 2.0f / static_cast<float>(beams - 1);
  scan.angle_max = 1.0f;
  scan.range_min = 0.1f;
  scan.range_max = 5.0f;
  scan.ranges.assign(beams, 2.0f);
  return scan;
}

geometry_msgs::TransformStamped Tf(double stamp, const std::string& parent, const std::string& child, double x) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(stamp);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = ToRosTransform(core::Pose2D(x, 0.0, 0.0));
  return t;
}

class OfflineMapperTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    dir_ = fs::temp_directory_path() / ("sar_slam_offline_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OfflineMapperTest, DropsAndCountsEveryKindOfBadScan) {
  const std::string bag_path = (dir_ / "bad.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(Tf(1.0, "base_link", "base_laser", 0.1));
    bag.write("/tf_static", ros::Time(1.0), statics);
    for (int i = 0; i <= 20; ++i) {  // odometry from 1 s to 11 s, 0.5 s apart
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Tf(1.0 + 0.5 * i, "odom", "base_link", 0.05 * i));
      bag.write("/tf", ros::Time(1.0 + 0.5 * i), tf);
    }
    // Bag time is the receive time; rosbag replays in bag-time order, so a header stamp that goes
    // backwards shows up as a late message with an early stamp.
    auto write = [&](const sensor_msgs::LaserScan& s, double received = 0.0) {
      bag.write("/scan", received > 0.0 ? ros::Time(received) : s.header.stamp, s);
    };
    write(Scan(2.0, 11));                 // used
    write(Scan(3.0, 11));                 // used
    write(Scan(3.5, 12));                 // beam count changed
    write(Scan(2.5, 11), 3.6);            // stamp goes backwards
    write(Scan(3.0, 11), 3.7);            // stamp repeats
    sensor_msgs::LaserScan nan_scan = Scan(4.0, 11);
    nan_scan.ranges[3] = std::numeric_limits<float>::quiet_NaN();
    nan_scan.ranges[4] = std::numeric_limits<float>::infinity();
    write(nan_scan);                      // used: NaN and inf beams are classified, not fatal
    sensor_msgs::LaserScan bad_header = Scan(5.0, 11);
    bad_header.range_max = -1.0f;
    write(bad_header);                    // invalid header
    write(Scan(6.0, 11, "camera"));       // no base_link -> camera transform
    write(Scan(12.0, 11));                // after the last odometry: no odometry at the stamp
    write(Scan(7.0, 11));                 // used
    // Ground truth: two good poses (out of stamp order) and one with a non-unit quaternion.
    nav_msgs::Odometry truth;
    truth.header.frame_id = "world";
    truth.pose.pose.orientation.w = 1.0;
    truth.header.stamp = ros::Time(3.0);
    truth.pose.pose.position.x = 0.2;
    bag.write("/ground_truth/odom", truth.header.stamp, truth);
    truth.header.stamp = ros::Time(2.0);
    truth.pose.pose.position.x = 0.1;
    bag.write("/ground_truth/odom", ros::Time(3.1), truth);
    truth.header.stamp = ros::Time(4.0);
    truth.pose.pose.orientation.w = 5.0;
    bag.write("/ground_truth/odom", truth.header.stamp, truth);
  }
  OfflineMapperOptions options;
  options.bag = bag_path;
  options.out_dir = (dir_ / "out").string();
  const core::Result<OfflineMapperReport> result = RunOfflineMapper(options);
  ASSERT_TRUE(result.ok()) << result.error();
  const OfflineMapperReport& r = result.value();
  EXPECT_EQ(r.scans_read, 10u);
  EXPECT_EQ(r.scans_used, 4u);
  const std::map<std::string, std::size_t> expected = {{"beam_count_changed", 1},
                                                       {"invalid_scan_header", 1},
                                                       {"no_laser_mount_transform: unknown_frame", 1},
                                                       {"no_odometry_at_stamp: future", 1},
                                                       {"stamp_not_increasing", 2}};
  EXPECT_EQ(r.dropped, expected);
  // The trajectory holds the interpolated odometry at each used scan: x = 0.1 (t - 1).
  const core::TumReadResult tum = core::ReadTumFile(options.out_dir + "/trajectory.tum");
  ASSERT_EQ(tum.poses.size(), 4u);
  EXPECT_DOUBLE_EQ(tum.poses[0].stamp, 2.0);
  EXPECT_NEAR(tum.poses[0].pose.x, 0.1, 1e-9);
  EXPECT_NEAR(tum.poses[2].pose.x, 0.3, 1e-9);
  EXPECT_NEAR(tum.poses[3].pose.x, 0.6, 1e-9);
  for (const char* file : {"map.pgm", "map.yaml", "map.png", "stats.json"}) {
    EXPECT_TRUE(fs::exists(options.out_dir + "/" + file)) << file;
  }
  // The bag's ground truth, in stamp order, the malformed pose counted.
  const core::TumReadResult truth = core::ReadTumFile(options.out_dir + "/ground_truth.tum");
  ASSERT_EQ(truth.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(truth.poses[0].stamp, 2.0);
  EXPECT_NEAR(truth.poses[1].pose.x, 0.2, 1e-12);
  EXPECT_EQ(r.ground_truth_poses, 2u);
  EXPECT_EQ(r.ground_truth_skipped, 1u);
  std::ifstream stats(options.out_dir + "/stats.json");
  const std::string json((std::istreambuf_iterator<char>(stats)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"stamp_not_increasing\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"scans_used\": 4"), std::string::npos) << json;
  // The odometry pipeline has no particles and no sub-maps: null, not a made-up 0 or 1.
  for (const char* key : {"submaps", "resamplings", "wide_climbs", "prior_floor_linear", "odometry_scale"}) {
    EXPECT_NE(json.find("\"" + std::string(key) + "\": null"), std::string::npos) << key << " in " << json;
  }
}

TEST_F(OfflineMapperTest, UnreadableInputsAreErrorsNotCrashes) {
  std::ofstream(dir_ / "text.bag") << "not a bag\n";
  OfflineMapperOptions options;
  options.out_dir = (dir_ / "out").string();
  options.bag = (dir_ / "text.bag").string();
  auto result = RunOfflineMapper(options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().find("cannot read bag"), std::string::npos) << result.error();
  options.bag = (dir_ / "absent.bag").string();
  EXPECT_EQ(RunOfflineMapper(options).error(), "cannot read bag '" + options.bag + "': no such file");
  options.bag = (dir_ / "text.bag").string();
  EXPECT_FALSE(fs::exists(options.out_dir)) << "nothing is written for an unreadable bag";

  const std::string empty = (dir_ / "empty.bag").string();
  { rosbag::Bag bag(empty, rosbag::bagmode::Write); }
  options.bag = empty;
  result = RunOfflineMapper(options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().find("no messages on /scan"), std::string::npos) << result.error();

  options.pipeline = "nonsense";
  result = RunOfflineMapper(options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().find("unknown pipeline 'nonsense'"), std::string::npos);
}

// A folder used again holds one run: an earlier run's ground truth and sub-maps, which this run (the
// odometry pipeline, a bag without ground truth) does not write, are removed and named in the
// report; files of other names stay.
TEST_F(OfflineMapperTest, AnEarlierRunsOutputsThisRunDoesNotWriteAreRemoved) {
  const std::string bag_path = (dir_ / "plain.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(Tf(1.0, "base_link", "base_laser", 0.0));
    bag.write("/tf_static", ros::Time(1.0), statics);
    for (int i = 1; i <= 5; ++i) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Tf(i, "odom", "base_link", 0.1 * i));
      bag.write("/tf", ros::Time(i), tf);
    }
    for (int i = 2; i <= 4; ++i) bag.write("/scan", ros::Time(i), Scan(i, 11));
  }
  const fs::path out = dir_ / "reused";
  fs::create_directories(out / "submaps");
  for (const char* stale : {"ground_truth.tum", "submaps.json", "submaps/000.pgm", "submaps/000.yaml", "submaps/notes.txt",
                            "mine.txt"}) {
    std::ofstream(out / stale) << "from before\n";
  }
  OfflineMapperOptions options;
  options.bag = bag_path;
  options.out_dir = out.string();
  const core::Result<OfflineMapperReport> result = RunOfflineMapper(options);
  ASSERT_TRUE(result.ok()) << result.error();
  EXPECT_EQ(result.value().removed_stale,
            (std::vector<std::string>{"ground_truth.tum", "submaps.json", "submaps/ (2 grid files)"}));
  for (const char* gone : {"ground_truth.tum", "submaps.json", "submaps/000.pgm", "submaps/000.yaml"}) {
    EXPECT_FALSE(fs::exists(out / gone)) << gone;
  }
  EXPECT_TRUE(fs::exists(out / "submaps/notes.txt"));
  EXPECT_TRUE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::exists(out / "trajectory.tum"));
}

TEST_F(OfflineMapperTest, NoUsableScanIsAnError) {
  const std::string bag_path = (dir_ / "notf.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    const sensor_msgs::LaserScan s = Scan(2.0, 11);
    bag.write("/scan", s.header.stamp, s);
  }
  OfflineMapperOptions options;
  options.bag = bag_path;
  options.out_dir = (dir_ / "out").string();
  const auto result = RunOfflineMapper(options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().find("no usable scan"), std::string::npos) << result.error();
  // It says why: the scan had no odometry (the bag has no tf at all).
  EXPECT_NE(result.error().find("(1 read, dropped: 1 no_odometry_at_stamp: "), std::string::npos) << result.error();
}

}  // namespace
}  // namespace sar_slam::ros_bridge
