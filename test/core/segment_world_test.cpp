#include "sar_slam/core/sim/segment_world.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sar_slam::core {
namespace {

TEST(SegmentWorld, AxisAlignedAndObliqueRanges) {
  SegmentWorld world;
  world.AddBox({-2.0, -1.0}, {3.0, 4.0});
  const Eigen::Vector2d o(0.0, 0.0);
  EXPECT_DOUBLE_EQ(*world.CastRay(o, 0.0, 10.0), 3.0);
  EXPECT_DOUBLE_EQ(*world.CastRay(o, M_PI, 10.0), 2.0);
  EXPECT_NEAR(*world.CastRay(o, M_PI / 2.0, 10.0), 4.0, 1e-12);
  EXPECT_NEAR(*world.CastRay(o, -M_PI / 2.0, 10.0), 1.0, 1e-12);
  // 30 deg up from the x axis meets x = 3 at y = 3 tan 30 < 4: range 3 / cos 30.
  EXPECT_NEAR(*world.CastRay(o, M_PI / 6.0, 10.0), 3.0 / std::cos(M_PI / 6.0), 1e-12);
  // Into the corner (3, 4): range 5.
  EXPECT_NEAR(*world.CastRay(o, std::atan2(4.0, 3.0), 10.0), 5.0, 1e-12);
  EXPECT_FALSE(world.CastRay(o, 0.0, 2.5).has_value());  // wall beyond max range
}

TEST(SegmentWorld, ObliqueWall) {
  SegmentWorld world;
  world.AddWall({2.0, -5.0}, {2.0 + 10.0, 5.0});  // a 45 deg wall through (7, 0)
  EXPECT_NEAR(*world.CastRay({0.0, 0.0}, 0.0, 20.0), 7.0, 1e-12);
  // Perpendicular distance from the origin to the line x - y = 7 is 7 / sqrt(2), along -45 deg.
  EXPECT_NEAR(*world.CastRay({0.0, 0.0}, -M_PI / 4.0, 20.0), 7.0 / std::sqrt(2.0), 1e-12);
}

TEST(SimulateScan, UrgProfileGeometryAndNoReturns) {
  const LaserProfile urg = LaserProfile::HokuyoUrg04lx();
  EXPECT_EQ(urg.beams, 683);
  EXPECT_NEAR(urg.angle_increment * 180.0 / M_PI, 0.3515625, 1e-12);
  EXPECT_NEAR((urg.beams - 1) * urg.angle_increment * 180.0 / M_PI, 239.765625, 1e-9);
  SegmentWorld world;
  world.AddWall({1.0, -10.0}, {1.0, 10.0});
  const LaserScan scan = SimulateScan(world, Pose2D(0.0, 0.0, 0.0), urg, 5.0, nullptr);
  ASSERT_EQ(scan.ranges.size(), 683u);
  EXPECT_FLOAT_EQ(scan.ranges[341], 1.0f);  // the middle beam points straight ahead
  EXPECT_TRUE(std::isinf(scan.ranges[0]));  // pointing backwards at -120 deg: nothing there
  EXPECT_FLOAT_EQ(scan.range_max, 5.6f);
  EXPECT_DOUBLE_EQ(scan.stamp, 5.0);
}

TEST(SimulateScan, SeededNoiseIsReproducible) {
  SegmentWorld world;
  world.AddBox({-3.0, -3.0}, {3.0, 3.0});
  std::mt19937_64 a(11), b(11);
  const LaserProfile urg = LaserProfile::HokuyoUrg04lx();
  EXPECT_EQ(SimulateScan(world, Pose2D(), urg, 0.0, &a).ranges, SimulateScan(world, Pose2D(), urg, 0.0, &b).ranges);
}

}  // namespace
}  // namespace sar_slam::core

namespace sar_slam::core {
namespace {

double DistanceToSegment(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (s.a + t * e - p).norm();
}

TEST(DriveWaypoints, DemoRouteIsDrivenWithoutTouchingAWall) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions options;
  const std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 100.0, options);
  ASSERT_GT(frames.size(), 100u);
  // It reached the last waypoint (the bound on frames was not what stopped it).
  EXPECT_LT((frames.back().truth.translation() - demo.waypoints.back()).norm(), options.waypoint_tolerance + 0.06);
  double closest = 1e9;
  for (const DriveFrame& f : frames) {
    for (const Segment& s : demo.world.segments()) closest = std::min(closest, DistanceToSegment(f.truth.translation(), s));
  }
  EXPECT_GT(closest, 0.35) << "the robot (radius ~0.25 m) came within " << closest << " m of a wall";
  // Stamps advance at the rate; odometry drifts away from the truth but not wildly.
  EXPECT_NEAR(frames[1].stamp - frames[0].stamp, 0.1, 1e-12);
  EXPECT_NEAR(frames.back().stamp, 100.0 + 0.1 * static_cast<double>(frames.size() - 1), 1e-9);
  const double drift = (frames.back().odom.translation() - frames.back().truth.translation()).norm();
  EXPECT_GT(drift, 0.1);
  EXPECT_LT(drift, 5.0);
}

TEST(DriftOdometry, NoDriftFollowsTheTruth) {
  std::mt19937_64 rng(5);
  const OdometryDrift none{0.0, 0.0, 0.0, 0.0, 0.0};
  const Pose2D p = DriftOdometry(Pose2D(), {1.0, 0.5}, none, rng);
  const Pose2D q = IntegrateArc(Pose2D(), {1.0, 0.5});
  EXPECT_DOUBLE_EQ(p.x, q.x);
  EXPECT_DOUBLE_EQ(p.theta, q.theta);
  // Heading bias alone: 1 m straight gives exactly the bias in heading.
  const OdometryDrift bias{0.0, 0.01, 0.0, 0.0, 0.0};
  EXPECT_NEAR(DriftOdometry(Pose2D(), {1.0, 0.0}, bias, rng).theta, 0.01, 1e-15);
}

}  // namespace
}  // namespace sar_slam::core
