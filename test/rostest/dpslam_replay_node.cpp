// Test node of dpslam_replay.test: bags/demo_office.bag replayed through replay.launch into the
// dpslam node of dpslam.launch (on the bag's clock), with numeric oracles.
//
// 1. Starts `roslaunch sar_slam replay.launch` as its own child, paused (rosbag play --pause, -u for
//    the first `duration` s), and resumes it once the dpslam node is connected to the player.
// 2. Records the last /dpslam/pose, the map -> odom broadcasts, /map and /diagnostics; what was
//    sent (scan stamps, ground truth, odometry) is read from the bag itself.
// 3. Asserts: every scan sent was processed (none dropped: the rate leaves the filter time);
//    /map holds walls and free space; map -> odom came at >= 20 Hz of the bag's clock; the final
//    /dpslam/pose is within tolerance of /ground_truth/odom, its heading closer than odometry's;
//    /dpslam/submap delivered a chain of sub-maps (ids in order, each starting where the last
//    ended, within the cut limits), each one's relative pose near the ground truth's.
#include "sar_slam/ros/msg_conversion.h"
#include "sar_slam/ros/submap_conversion.h"

#include "../support/child_process.h"
#include "../support/datasets.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/network.h>
#include <std_srvs/SetBool.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sar_slam::ros_bridge {
namespace {

constexpr double kReplayTimeoutSeconds = 50.0;

std::uint64_t Count(const std::map<std::string, std::string>& values, const std::string& key) {
  const auto it = values.find(key);
  return it == values.end() ? 0 : std::stoull(it->second);
}

// The XML-RPC URI of `node`, from the master; "" when it is not registered.
std::string NodeUri(const std::string& node) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false)) return "";
  return static_cast<std::string>(payload);
}

// Whether `subscriber` has a live connection from `publisher` on every topic of `topics` (its
// getBusInfo): a subscription registered with the master is not yet a connection, and what is
// published before the connection exists is lost.
bool Connected(const std::string& subscriber, const std::string& publisher, const std::vector<std::string>& topics) {
  const std::string subscriber_uri = NodeUri(subscriber), publisher_uri = NodeUri(publisher);
  std::string host;
  std::uint32_t port = 0;
  if (subscriber_uri.empty() || publisher_uri.empty() || !ros::network::splitURI(subscriber_uri, host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  if (!client.execute("getBusInfo", args, result) || result.size() < 3) return false;
  XmlRpc::XmlRpcValue& connections = result[2];
  for (const std::string& topic : topics) {
    bool found = false;
    for (int i = 0; i < connections.size() && !found; ++i) {
      XmlRpc::XmlRpcValue& c = connections[i];
      found = c.size() >= 6 && static_cast<std::string>(c[4]) == topic && static_cast<std::string>(c[2]) == "i" &&
              static_cast<std::string>(c[1]) == publisher_uri && static_cast<bool>(c[5]);
    }
    if (!found) return false;
  }
  return true;
}

TEST(DpSlamReplay, DemoBagEveryScanProcessedAndTheFinalPoseNearTheGroundTruth) {
  ros::NodeHandle private_nh("~");
  double rate = 0.5, duration = 12.0, position_tolerance = 0.2, angle_tolerance = 0.03;
  private_nh.param("rate", rate, rate);
  private_nh.param("duration", duration, duration);
  private_nh.param("position_tolerance", position_tolerance, position_tolerance);
  private_nh.param("angle_tolerance", angle_tolerance, angle_tolerance);
  const std::string bag_path = test::SourcePath("bags/demo_office.bag");

  ros::NodeHandle nh;
  ros::CallbackQueue queue;
  nh.setCallbackQueue(&queue);
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose;
  std::optional<nav_msgs::OccupancyGrid> map;
  std::optional<nav_msgs::Path> trajectory;
  std::vector<ros::Time> map_to_odom;
  std::map<std::string, std::string> diagnostics;
  std::vector<sar_slam::Submap> submaps;
  const std::vector<ros::Subscriber> subs = {
      nh.subscribe<sar_slam::Submap>("/dpslam/submap", 100,
                                     [&](const sar_slam::Submap::ConstPtr& m) { submaps.push_back(*m); }),
      nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
          "/dpslam/pose", 2000, [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) { pose = *m; }),
      nh.subscribe<nav_msgs::OccupancyGrid>("/map", 10, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { map = *m; }),
      nh.subscribe<nav_msgs::Path>("/trajectory", 10, [&](const nav_msgs::Path::ConstPtr& m) { trajectory = *m; }),
      nh.subscribe<tf2_msgs::TFMessage>("/tf", 4000,
                                        [&](const tf2_msgs::TFMessage::ConstPtr& m) {
                                          for (const auto& t : m->transforms) {
                                            if (t.header.frame_id == "map" && t.child_frame_id == "odom") {
                                              map_to_odom.push_back(t.header.stamp);
                                            }
                                          }
                                        }),
      nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100,
                                                     [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
                                                       for (const auto& status : m->status) {
                                                         if (status.name.find("DP-SLAM") == std::string::npos) continue;
                                                         diagnostics.clear();
                                                         for (const auto& kv : status.values) diagnostics[kv.key] = kv.value;
                                                       }
                                                     })};
  const auto serve_until = [&](const std::function<bool()>& done, double seconds) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(seconds);
    while (!done() && ros::ok() && ros::WallTime::now() < deadline) queue.callAvailable(ros::WallDuration(0.05));
    return done();
  };
  // What the replay will send, read from the bag itself: the scan stamps of the first `duration` s,
  // the ground truth and the odometry.
  std::vector<ros::Time> scan_stamps;
  std::map<ros::Time, core::Pose2D> ground_truth;
  std::map<ros::Time, core::Pose2D> wheel_odometry;  // /odom, which the bag's tf odom -> base_link repeats
  {
    rosbag::Bag bag(bag_path);
    rosbag::View all(bag);
    const ros::Time end = all.getBeginTime() + ros::Duration(duration);
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/scan"), all.getBeginTime(), end)) {
      scan_stamps.push_back(m.instantiate<sensor_msgs::LaserScan>()->header.stamp);
    }
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/ground_truth/odom"))) {
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      const auto p = FromRosPose(odom->pose.pose);
      if (p) ground_truth[odom->header.stamp] = *p;
    }
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/odom"))) {
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      const auto p = FromRosPose(odom->pose.pose);
      if (p) wheel_odometry[odom->header.stamp] = *p;
    }
  }
  const std::size_t expected_scans = scan_stamps.size();
  ASSERT_GT(expected_scans, 100u);

  // The replay starts paused; it is resumed once the dpslam node and this one are connected to it.
  const ros::WallTime start = ros::WallTime::now();
  test::Child replay({"roslaunch", "sar_slam", "replay.launch", "bag:=" + bag_path, "rate:=" + std::to_string(rate),
                      "rviz:=false", "robot:=none", "play_args:=--pause --quiet -u " + std::to_string(duration)});
  ASSERT_TRUE(replay.started());
  ASSERT_TRUE(serve_until(
      [&] {
        return Connected("/dpslam", "/player", {"/scan", "/tf", "/tf_static"}) &&
               Connected(ros::this_node::getName(), "/player", {"/tf"});
      },
      30.0))
      << "the dpslam node never connected to the replay's /scan, /tf and /tf_static";
  std_srvs::SetBool resume;
  resume.request.data = false;
  ASSERT_TRUE(ros::service::call("/player/pause_playback", resume) && resume.response.success);
  const bool finished = serve_until(
      [&] {
        const std::uint64_t dropped = Count(diagnostics, "scans dropped");
        return Count(diagnostics, "scans processed") + dropped >= expected_scans &&
               (dropped > 0 || (pose && pose->header.stamp == scan_stamps.back()));
      },
      kReplayTimeoutSeconds);
  const double wall = (ros::WallTime::now() - start).toSec();
  replay.Stop();
  ASSERT_TRUE(finished) << "after " << wall << " s: "
                        << Count(diagnostics, "scans processed") << " processed";
  std::cout << "replayed " << expected_scans << " scans in " << wall << " s wall at rate " << rate << "; mean processing "
            << diagnostics["processing time mean ms"] << " ms, max " << diagnostics["processing time max ms"] << " ms\n";

  // Every scan sent was processed.
  EXPECT_EQ(Count(diagnostics, "scans received"), expected_scans);
  EXPECT_EQ(Count(diagnostics, "scans processed"), expected_scans);
  EXPECT_EQ(Count(diagnostics, "scans dropped"), 0u);

  // /map: the office's walls and the free space the robot saw.
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->header.frame_id, "map");
  const std::size_t occupied = std::count(map->data.begin(), map->data.end(), 100);
  const std::size_t free = std::count(map->data.begin(), map->data.end(), 0);
  EXPECT_GT(occupied, 500u);
  EXPECT_GT(free, 5000u);

  // map -> odom at >= 20 Hz of the bag's clock over the replay (rosbag play advances /clock in
  // steps of rate / 100 s, so single gaps are quantised to those steps; the mean rate is not).
  ASSERT_GE(map_to_odom.size(), 2u);
  std::sort(map_to_odom.begin(), map_to_odom.end());
  const double span = (map_to_odom.back() - map_to_odom.front()).toSec();
  const double broadcast_rate = (map_to_odom.size() - 1) / span;
  double max_gap = 0.0;
  for (std::size_t i = 1; i < map_to_odom.size(); ++i) max_gap = std::max(max_gap, (map_to_odom[i] - map_to_odom[i - 1]).toSec());
  std::cout << "map -> odom: " << map_to_odom.size() << " broadcasts over " << span << " s of bag time, "
            << broadcast_rate << " Hz, largest gap " << max_gap << " s\n";
  EXPECT_GE(broadcast_rate, 19.5);
  EXPECT_GT(span, 0.8 * duration);
  // Never before the first scan: the first broadcast is stamped after it (plus the tolerance).
  EXPECT_GT(map_to_odom.front(), scan_stamps.front());

  // The odometry at the first and last scan.
  const auto odom_first = wheel_odometry.find(scan_stamps.front());
  const auto odom_last = wheel_odometry.find(scan_stamps.back());
  ASSERT_NE(odom_first, wheel_odometry.end());
  ASSERT_NE(odom_last, wheel_odometry.end());

  // Against the ground truth: the map frame is the odometry frame at the first scan, so the true
  // pose in the map frame is odom(first) * gt(first)^-1 * gt(last). Odometry alone is the baseline.
  const auto gt_first = ground_truth.find(scan_stamps.front());
  const auto gt_last = ground_truth.find(scan_stamps.back());
  ASSERT_NE(gt_first, ground_truth.end());
  ASSERT_NE(gt_last, ground_truth.end());
  const core::Pose2D truth = odom_first->second * core::Between(gt_first->second, gt_last->second);
  const auto published = FromRosPoseWithCovariance(*pose);
  ASSERT_TRUE(published.has_value());
  const core::Pose2D& estimate = published->value.pose;
  const auto position_error = [&truth](const core::Pose2D& p) { return std::hypot(p.x - truth.x, p.y - truth.y); };
  const auto angle_error = [&truth](const core::Pose2D& p) { return std::abs(core::AngleDiff(p.theta, truth.theta)); };
  std::cout << "final /dpslam/pose " << estimate << " is " << position_error(estimate) << " m, " << angle_error(estimate)
            << " rad from the truth " << truth << "; odometry " << odom_last->second << " is "
            << position_error(odom_last->second) << " m, " << angle_error(odom_last->second) << " rad from it\n";
  EXPECT_LT(position_error(estimate), position_tolerance);
  EXPECT_LT(angle_error(estimate), angle_tolerance);
  // The heading is where odometry drifts first (0.044 rad in these 12 s); over so short a run the
  // odometry's position is still within about the filter's own spread, so it is not compared.
  EXPECT_LT(angle_error(estimate), angle_error(odom_last->second));
  // /trajectory (published with each /map): the best particle's pose at each of the first scans, in
  // order, each close to the truth at its stamp, and closer than the odometry gets (measured: at
  // most 0.047 m over 101 poses, the odometry up to 0.13 m).
  ASSERT_TRUE(trajectory.has_value());
  EXPECT_EQ(trajectory->header.frame_id, "map");
  ASSERT_GE(trajectory->poses.size(), expected_scans / 2);
  ASSERT_LE(trajectory->poses.size(), expected_scans);
  EXPECT_EQ(trajectory->header.stamp, trajectory->poses.back().header.stamp);
  double worst_trajectory_error = 0.0, worst_odometry_error = 0.0;
  for (std::size_t i = 0; i < trajectory->poses.size(); ++i) {
    const geometry_msgs::PoseStamped& stamped = trajectory->poses[i];
    // The filter keeps stamps as double seconds: equal to the scan's within a microsecond.
    ASSERT_NEAR((stamped.header.stamp - scan_stamps[i]).toSec(), 0.0, 1e-6) << "trajectory pose " << i;
    const auto p = FromRosPose(stamped.pose);
    const auto gt = ground_truth.find(scan_stamps[i]);
    ASSERT_TRUE(p.has_value());
    ASSERT_NE(gt, ground_truth.end());
    const core::Pose2D true_pose = odom_first->second * core::Between(gt_first->second, gt->second);
    worst_trajectory_error = std::max(worst_trajectory_error, std::hypot(p->x - true_pose.x, p->y - true_pose.y));
    const auto odometry = wheel_odometry.find(scan_stamps[i]);
    ASSERT_NE(odometry, wheel_odometry.end());
    worst_odometry_error =
        std::max(worst_odometry_error, std::hypot(odometry->second.x - true_pose.x, odometry->second.y - true_pose.y));
  }
  std::cout << "/trajectory: " << trajectory->poses.size() << " poses, at most " << worst_trajectory_error
            << " m from the truth; the odometry at most " << worst_odometry_error << " m\n";
  EXPECT_LT(worst_trajectory_error, 0.1);
  EXPECT_LT(worst_trajectory_error, worst_odometry_error);
  // The covariance is the particle cloud's: symmetric, with positive variances after the motion.
  const Eigen::Matrix3d& covariance = published->value.covariance;
  EXPECT_NEAR((covariance - covariance.transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_GT(covariance(0, 0), 0.0);
  EXPECT_GT(covariance(2, 2), 0.0);

  // Sub-maps (dpslam_replay.yaml cuts every metre of odometry): a continuous chain, each segment's
  // relative pose close to the ground truth's over the same two stamps.
  std::cout << submaps.size() << " sub-maps\n";
  EXPECT_EQ(Count(diagnostics, "submaps published"), submaps.size());
  ASSERT_GE(submaps.size(), 3u);
  std::optional<core::Submap> previous;
  for (std::size_t k = 0; k < submaps.size(); ++k) {
    std::string error;
    const std::optional<core::Submap> submap = FromRosSubmap(submaps[k], &error);
    ASSERT_TRUE(submap.has_value()) << "sub-map " << k << ": " << error;
    EXPECT_EQ(submaps[k].header.frame_id, "map");
    EXPECT_EQ(submap->id, k);
    EXPECT_GE(submap->trajectory.size(), 2u);
    EXPECT_LE(submap->trajectory.size(), 100u);
    EXPECT_GT(std::count(submap->grid.cells.begin(), submap->grid.cells.end(), core::kMapOccupied), 50)
        << "sub-map " << k << "'s grid holds no walls";
    if (previous) {
      EXPECT_EQ(submap->start.stamp, previous->end.stamp) << "sub-map " << k;
      EXPECT_NEAR(submap->start.pose.x, previous->end.pose.x, 1e-9) << "sub-map " << k;
      EXPECT_NEAR(submap->start.pose.y, previous->end.pose.y, 1e-9) << "sub-map " << k;
    }
    const auto gt_start = ground_truth.find(ToRosTime(submap->start.stamp));
    const auto gt_end = ground_truth.find(ToRosTime(submap->end.stamp));
    ASSERT_NE(gt_start, ground_truth.end());
    ASSERT_NE(gt_end, ground_truth.end());
    const core::Pose2D truth_relative = core::Between(gt_start->second, gt_end->second);
    const core::Pose2D relative = submap->relative();
    const double position = std::hypot(relative.x - truth_relative.x, relative.y - truth_relative.y);
    const double angle = std::abs(core::AngleDiff(relative.theta, truth_relative.theta));
    std::cout << "sub-map " << k << ": " << submap->trajectory.size() << " scans, relative pose " << position << " m, "
              << angle << " rad from the truth's\n";
    EXPECT_LT(position, 0.15) << "sub-map " << k;  // worst 0.096 m with these 5 particles
    EXPECT_LT(angle, 0.03) << "sub-map " << k;
    previous = submap;
  }
}

}  // namespace
}  // namespace sar_slam::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "dpslam_replay_test");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
