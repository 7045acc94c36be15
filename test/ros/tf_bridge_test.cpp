#include "sar_slam/ros/tf_bridge.h"

#include "sar_slam/ros/msg_conversion.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace sar_slam::ros_bridge {
namespace {

void AddTransform(tf2::BufferCore* buffer, const std::string& parent, const std::string& child,
                  const core::Pose2D& child_in_parent, double stamp, bool is_static = false) {
  geometry_msgs::TransformStamped msg = ToRosTransformStamped(child_in_parent, stamp, parent, child);
  ASSERT_TRUE(buffer->setTransform(msg, "tf_bridge_test", is_static));
}

// odom -> base_link at 10 s and 20 s, base_link -> base_laser static.
class TfBridgeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    AddTransform(&buffer_, "odom", "base_link", core::Pose2D(0.0, 0.0, 0.0), 10.0);
    AddTransform(&buffer_, "odom", "base_link", core::Pose2D(2.0, 4.0, 1.0), 20.0);
    AddTransform(&buffer_, "base_link", "base_laser", core::Pose2D(0.5, 0.0, M_PI / 2.0), 0.0, true);
  }

  tf2::BufferCore buffer_{ros::Duration(100.0)};
  TfBridge bridge_{buffer_};
};

TEST_F(TfBridgeTest, InterpolatesExactlyBetweenTwoStamps) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("odom", "base_link", ros::Time(15u, 0u));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.failure, TfFailure::kNone);
  EXPECT_EQ(lookup.error, "");
  EXPECT_EQ(lookup.transform_stamp, ros::Time(15u, 0u));
  // Halfway: translation averaged, rotation slerped to half the angle.
  EXPECT_EQ(lookup.pose->x, 1.0);
  EXPECT_EQ(lookup.pose->y, 2.0);
  EXPECT_NEAR(lookup.pose->theta, 0.5, 1e-15);

  const Pose2DLookup quarter = bridge_.LookupPose2D("odom", "base_link", ros::Time(12u, 500000000u));
  ASSERT_TRUE(quarter.ok()) << quarter.error;
  EXPECT_EQ(quarter.pose->x, 0.5);
  EXPECT_EQ(quarter.pose->y, 1.0);
  EXPECT_NEAR(quarter.pose->theta, 0.25, 1e-15);
}

TEST_F(TfBridgeTest, EndpointsAreTheStoredTransforms) {
  const Pose2DLookup first = bridge_.LookupPose2D("odom", "base_link", ros::Time(10u, 0u));
  ASSERT_TRUE(first.ok()) << first.error;
  EXPECT_EQ(first.pose->x, 0.0);
  EXPECT_EQ(first.pose->theta, 0.0);
  const Pose2DLookup last = bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 0u));
  ASSERT_TRUE(last.ok()) << last.error;
  EXPECT_EQ(last.pose->x, 2.0);
  EXPECT_EQ(last.pose->y, 4.0);
  EXPECT_NEAR(last.pose->theta, 1.0, 1e-15);
}

TEST_F(TfBridgeTest, InverseDirectionGivesTheInversePose) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("base_link", "odom", ros::Time(20u, 0u));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  const core::Pose2D expected = core::Pose2D(2.0, 4.0, 1.0).inverse();
  EXPECT_NEAR(lookup.pose->x, expected.x, 1e-14);
  EXPECT_NEAR(lookup.pose->y, expected.y, 1e-14);
  EXPECT_NEAR(lookup.pose->theta, expected.theta, 1e-14);
}

TEST_F(TfBridgeTest, ComposesStaticTransforms) {
  // Static only: valid at any stamp, reported at stamp zero.
  const Pose2DLookup mount = bridge_.LookupPose2D("base_link", "base_laser", ros::Time(12345u, 0u));
  ASSERT_TRUE(mount.ok()) << mount.error;
  EXPECT_EQ(mount.transform_stamp, ros::Time(0u, 0u));
  EXPECT_EQ(mount.pose->x, 0.5);
  EXPECT_EQ(mount.pose->y, 0.0);
  EXPECT_NEAR(mount.pose->theta, M_PI / 2.0, 1e-15);

  // A second static link on top: base_laser -> laser_optical at (0.1, 0.2, pi/2) in base_laser.
  // In base_link: (0.5, 0) + R(pi/2) (0.1, 0.2) = (0.3, 0.1), heading pi.
  AddTransform(&buffer_, "base_laser", "laser_optical", core::Pose2D(0.1, 0.2, M_PI / 2.0), 0.0, true);
  const Pose2DLookup chained = bridge_.LookupPose2D("base_link", "laser_optical", ros::Time(3u, 0u));
  ASSERT_TRUE(chained.ok()) << chained.error;
  EXPECT_NEAR(chained.pose->x, 0.3, 1e-15);
  EXPECT_NEAR(chained.pose->y, 0.1, 1e-15);
  EXPECT_NEAR(core::AngleDiff(chained.pose->theta, M_PI), 0.0, 1e-15);

  // Dynamic and static together, at 15 s: odom->base_link (1, 2, 0.5) then the mount.
  const Pose2DLookup laser = bridge_.LookupPose2D("odom", "base_laser", ros::Time(15u, 0u));
  ASSERT_TRUE(laser.ok()) << laser.error;
  const core::Pose2D expected = core::Pose2D(1.0, 2.0, 0.5) * core::Pose2D(0.5, 0.0, M_PI / 2.0);
  EXPECT_NEAR(laser.pose->x, expected.x, 1e-14);
  EXPECT_NEAR(laser.pose->y, expected.y, 1e-14);
  EXPECT_NEAR(laser.pose->theta, expected.theta, 1e-14);
  EXPECT_EQ(laser.transform_stamp, ros::Time(15u, 0u));
}

// The tilt of the source's z axis: 0 level, pi upside down; the planar heading is that of its x
// axis either way (yaw 0.7, then rolled by pi about that x axis: still heading 0.7).
TEST_F(TfBridgeTest, ReportsHowFarTheSourceIsTiltedAndClassifiesLaserPlanes) {
  const auto add = [this](const std::string& child, double yaw, double roll) {
    geometry_msgs::TransformStamped t;
    t.header.frame_id = "base_link";
    t.child_frame_id = child;
    t.transform.translation.x = 0.2;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    t.transform.rotation.w = q.w();
    ASSERT_TRUE(buffer_.setTransform(t, "test", true));
  };
  add("laser_up", 0.7, 0.0);
  add("laser_down", 0.7, M_PI);
  add("laser_tilted", 0.7, 0.3);
  const Pose2DLookup up = bridge_.LookupPose2D("base_link", "laser_up", ros::Time(0));
  const Pose2DLookup down = bridge_.LookupPose2D("base_link", "laser_down", ros::Time(0));
  const Pose2DLookup tilted = bridge_.LookupPose2D("base_link", "laser_tilted", ros::Time(0));
  ASSERT_TRUE(up.ok() && down.ok() && tilted.ok());
  EXPECT_NEAR(up.tilt, 0.0, 1e-7);
  EXPECT_NEAR(down.tilt, M_PI, 1e-7);
  EXPECT_NEAR(tilted.tilt, 0.3, 1e-9);
  EXPECT_NEAR(down.pose->theta, 0.7, 1e-12);
  EXPECT_EQ(ClassifyLaserPlane(up.tilt), LaserPlane::kLevel);
  EXPECT_EQ(ClassifyLaserPlane(down.tilt), LaserPlane::kUpsideDown);
  EXPECT_EQ(ClassifyLaserPlane(tilted.tilt), LaserPlane::kTilted);
  EXPECT_EQ(ClassifyLaserPlane(kMaxLaserTiltRadians), LaserPlane::kLevel);
  EXPECT_EQ(ClassifyLaserPlane(kMaxLaserTiltRadians + 1e-9), LaserPlane::kTilted);
  EXPECT_EQ(ClassifyLaserPlane(M_PI - kMaxLaserTiltRadians), LaserPlane::kUpsideDown);
}

TEST_F(TfBridgeTest, UnknownFrameIsNamed) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("odom", "stereo_link", ros::Time(15u, 0u));
  EXPECT_FALSE(lookup.ok());
  EXPECT_FALSE(lookup.pose.has_value());
  EXPECT_EQ(lookup.failure, TfFailure::kUnknownFrame);
  EXPECT_EQ(lookup.error,
            "tf lookup 'odom' -> 'stereo_link': frame 'stereo_link' is unknown to tf; is the node that publishes "
            "it running (robot_state_publisher, odometry, SLAM) and is the name right?");
  EXPECT_EQ(bridge_.counts().failed(TfFailure::kUnknownFrame), 1u);
}

TEST_F(TfBridgeTest, EmptyFrameIsRefused) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("", "base_link", ros::Time(15u, 0u));
  EXPECT_EQ(lookup.failure, TfFailure::kInvalidFrame);
  EXPECT_FALSE(lookup.ok());
}

TEST_F(TfBridgeTest, LeadingSlashIsAccepted) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("/odom", "/base_link", ros::Time(15u, 0u));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.pose->x, 1.0);
}

TEST_F(TfBridgeTest, StaleTransformIsRefusedBeyondMaxAge) {
  const ros::Duration max_age(0.1);

  // 50 ms after the newest transform: held, not extrapolated.
  const Pose2DLookup held = bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 50000000u), max_age);
  ASSERT_TRUE(held.ok()) << held.error;
  EXPECT_EQ(held.transform_stamp, ros::Time(20u, 0u));
  EXPECT_EQ(held.pose->x, 2.0);
  EXPECT_EQ(held.pose->y, 4.0);

  // Exactly max_age late: still accepted (the tolerance is inclusive).
  EXPECT_TRUE(bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 100000000u), max_age).ok());

  // One nanosecond more: refused.
  const Pose2DLookup stale = bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 100000001u), max_age);
  EXPECT_FALSE(stale.ok());
  EXPECT_EQ(stale.failure, TfFailure::kFuture);
  EXPECT_EQ(stale.error,
            "tf lookup 'odom' -> 'base_link' at 20.100000001 s: the newest transform is at 20.000000000 s, "
            "0.100000001 s older, beyond max_age 0.100000000 s; its publisher is late or stopped (with a bag: is /tf recorded and "
            "use_sim_time set?)");

  // Without a tolerance any stamp after the newest is refused.
  EXPECT_EQ(bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 1u)).failure, TfFailure::kFuture);

  const TfLookupCounts counts = bridge_.counts();
  EXPECT_EQ(counts.held, 2u);
  EXPECT_EQ(counts.interpolated, 0u);
  EXPECT_EQ(counts.failed(TfFailure::kFuture), 2u);
  EXPECT_EQ(counts.TotalFailures(), 2u);
}

TEST_F(TfBridgeTest, StampBeforeTheBufferIsTooOld) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("odom", "base_link", ros::Time(9u, 999999999u));
  EXPECT_FALSE(lookup.ok());
  EXPECT_EQ(lookup.failure, TfFailure::kTooOld);
  // Also through a chain with a static link.
  EXPECT_EQ(bridge_.LookupPose2D("odom", "base_laser", ros::Time(5u, 0u)).failure, TfFailure::kTooOld);
}

TEST_F(TfBridgeTest, DisconnectedTreesHaveNoPath) {
  AddTransform(&buffer_, "world", "beacon", core::Pose2D(1.0, 1.0, 0.0), 15.0);
  const Pose2DLookup lookup = bridge_.LookupPose2D("odom", "beacon", ros::Time(15u, 0u));
  EXPECT_FALSE(lookup.ok());
  EXPECT_EQ(lookup.failure, TfFailure::kNoPath);
  EXPECT_EQ(lookup.error.rfind("tf lookup 'odom' -> 'beacon': the frames are not connected in one tf tree", 0), 0u)
      << lookup.error;
}

TEST_F(TfBridgeTest, TimeZeroGivesTheNewestTransform) {
  const Pose2DLookup lookup = bridge_.LookupPose2D("odom", "base_link", ros::Time(0u, 0u));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.transform_stamp, ros::Time(20u, 0u));
  EXPECT_EQ(lookup.pose->x, 2.0);
}

TEST_F(TfBridgeTest, CountsEveryOutcomeByReason) {
  bridge_.LookupPose2D("odom", "base_link", ros::Time(15u, 0u));
  bridge_.LookupPose2D("odom", "base_link", ros::Time(16u, 0u));
  bridge_.LookupPose2D("odom", "nowhere", ros::Time(15u, 0u));
  bridge_.LookupPose2D("odom", "base_link", ros::Time(1u, 0u));
  bridge_.LookupPose2D("odom", "base_link", ros::Time(30u, 0u), ros::Duration(1.0));
  bridge_.LookupPose2D("odom", "base_link", ros::Time(20u, 500000000u), ros::Duration(1.0));
  TfLookupCounts counts = bridge_.counts();
  EXPECT_EQ(counts.interpolated, 2u);
  EXPECT_EQ(counts.held, 1u);
  EXPECT_EQ(counts.failed(TfFailure::kNone), 0u);
  EXPECT_EQ(counts.failed(TfFailure::kUnknownFrame), 1u);
  EXPECT_EQ(counts.failed(TfFailure::kTooOld), 1u);
  EXPECT_EQ(counts.failed(TfFailure::kFuture), 1u);
  EXPECT_EQ(counts.failed(TfFailure::kNoPath), 0u);
  EXPECT_EQ(counts.TotalFailures(), 3u);

  bridge_.ResetCounts();
  counts = bridge_.counts();
  EXPECT_EQ(counts.interpolated, 0u);
  EXPECT_EQ(counts.TotalFailures(), 0u);
}

TEST(TfFailureNames, EveryReasonHasAName) {
  EXPECT_STREQ(ToString(TfFailure::kNone), "none");
  EXPECT_STREQ(ToString(TfFailure::kInvalidFrame), "invalid_frame");
  EXPECT_STREQ(ToString(TfFailure::kUnknownFrame), "unknown_frame");
  EXPECT_STREQ(ToString(TfFailure::kNoPath), "no_path");
  EXPECT_STREQ(ToString(TfFailure::kTooOld), "too_old");
  EXPECT_STREQ(ToString(TfFailure::kFuture), "future");
  EXPECT_STREQ(ToString(TfFailure::kInvalidTransform), "invalid_transform");
}

// ---- waiting (tf2_ros::Buffer, wall clock: ros::Time is not initialized in this binary) -----------

TEST(TfBridgeWait, ReturnsAtOnceWhenTheTransformIsThere) {
  tf2_ros::Buffer buffer;
  buffer.setUsingDedicatedThread(true);
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(1.0, 0.0, 0.0), 10.0);
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(3.0, 0.0, 0.0), 11.0);
  const TfBridge bridge(buffer);
  const Pose2DLookup lookup =
      bridge.WaitForPose2D("odom", "base_link", ros::Time(10u, 500000000u), ros::Duration(30.0));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.pose->x, 2.0);
}

TEST(TfBridgeWait, WaitsForATransformThatArrivesFromAnotherThread) {
  tf2_ros::Buffer buffer;
  buffer.setUsingDedicatedThread(true);
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(0.0, 0.0, 0.0), 10.0);
  const TfBridge bridge(buffer);
  // The listener thread's job, done once; the wait ends at the first poll after the data is in
  // (tf2_ros polls every 1 % of the timeout: 20 ms here), long before the 2 s timeout.
  std::thread listener([&buffer] { AddTransform(&buffer, "odom", "base_link", core::Pose2D(4.0, 0.0, 0.0), 12.0); });
  const Pose2DLookup lookup = bridge.WaitForPose2D("odom", "base_link", ros::Time(11u, 0u), ros::Duration(2.0));
  listener.join();
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.pose->x, 2.0);
  EXPECT_EQ(lookup.transform_stamp, ros::Time(11u, 0u));
}

TEST(TfBridgeWait, GivesUpAfterTheTimeoutAndSaysWhy) {
  tf2_ros::Buffer buffer;
  buffer.setUsingDedicatedThread(true);
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(0.0, 0.0, 0.0), 10.0);
  const TfBridge bridge(buffer);
  const auto start = std::chrono::steady_clock::now();
  const Pose2DLookup lookup = bridge.WaitForPose2D("odom", "base_link", ros::Time(11u, 0u), ros::Duration(0.05));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(lookup.ok());
  EXPECT_EQ(lookup.failure, TfFailure::kFuture);
  EXPECT_GE(waited, 0.05);
}

TEST(TfBridgeWait, DoesNotWaitWithoutAListenerThread) {
  // No thread fills this buffer, so blocking could never help: the lookup answers at once.
  tf2_ros::Buffer buffer;
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(0.0, 0.0, 0.0), 10.0);
  const TfBridge bridge(buffer);
  const auto start = std::chrono::steady_clock::now();
  const Pose2DLookup lookup = bridge.WaitForPose2D("odom", "base_link", ros::Time(11u, 0u), ros::Duration(30.0));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(lookup.failure, TfFailure::kFuture);
  EXPECT_LT(waited, 5.0);
}

TEST(TfBridgeWait, PlainBufferCoreLooksUpWithoutWaiting) {
  tf2::BufferCore buffer;
  AddTransform(&buffer, "odom", "base_link", core::Pose2D(1.0, 2.0, 0.0), 10.0);
  const TfBridge bridge(buffer);
  const Pose2DLookup lookup = bridge.WaitForPose2D("odom", "base_link", ros::Time(10u, 0u), ros::Duration(30.0));
  ASSERT_TRUE(lookup.ok()) << lookup.error;
  EXPECT_EQ(lookup.pose->y, 2.0);
  EXPECT_EQ(bridge.WaitForPose2D("odom", "base_link", ros::Time(50u, 0u), ros::Duration(30.0)).failure,
            TfFailure::kFuture);
}

}  // namespace
}  // namespace sar_slam::ros_bridge
