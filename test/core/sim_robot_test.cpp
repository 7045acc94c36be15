#include "sar_slam/core/sim/robot.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sar_slam::core {
namespace {

OdometryDrift NoDrift() {
  OdometryDrift d;
  d.scale_error = d.heading_bias_per_metre = d.noise_per_metre = d.heading_noise_per_metre = d.noise_per_radian = 0.0;
  return d;
}

TEST(SimRobot, ProfilesValidateAndAreFoundByName) {
  EXPECT_TRUE(RobotProfile::Pioneer3dx().Validate().ok());
  EXPECT_TRUE(RobotProfile::Crawler().Validate().ok());
  EXPECT_EQ(RobotProfile::ByName("crawler").value().name, "crawler");
  EXPECT_EQ(RobotProfile::ByName("roomba").error(), "unknown robot 'roomba' (known: pioneer3dx, crawler)");
  RobotProfile bad = RobotProfile::Pioneer3dx();
  bad.footprint_radius = -0.1;
  EXPECT_EQ(bad.Validate().message(), "robot pioneer3dx: footprint_radius must be positive and finite");
  EXPECT_THROW(SimRobot(bad, Pose2D(), NoDrift(), 1), std::invalid_argument);
}

TEST(SimRobot, ConstantCommandFollowsTheClosedFormArc) {
  RobotProfile p = RobotProfile::Pioneer3dx();
  p.max_accel = p.max_turn_accel = 1000.0;  // reach the command within the first step
  const SimWorld empty;
  SimRobot robot(p, Pose2D(1.0, 2.0, 0.0), NoDrift(), 1);
  robot.SetCommand(0.5, 0.25);  // radius 2 m
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(robot.Step(empty, 0.1).collided);
  const double theta = 0.25 * 10.0, radius = 2.0;
  EXPECT_TRUE(test::IsNearly(robot.truth(), Pose2D(1.0 + radius * std::sin(theta), 2.0 + radius * (1.0 - std::cos(theta)), theta), 1e-9));
  EXPECT_TRUE(test::IsNearly(robot.odom(), robot.truth(), 1e-12));  // no drift configured
}

TEST(SimRobot, AccelerationAndSpeedLimits) {
  const SimWorld empty;
  SimRobot robot(RobotProfile::Pioneer3dx(), Pose2D(), NoDrift(), 1);
  robot.SetCommand(5.0, 0.0);  // clamped to 0.75 m/s
  // 0.3 m/s²: after step k the speed is 0.03 k; the distance after 10 steps is 0.003 * (1 + ... + 10).
  for (int k = 1; k <= 10; ++k) {
    robot.Step(empty, 0.1);
    EXPECT_NEAR(robot.linear_velocity(), 0.03 * k, 1e-12);
  }
  EXPECT_NEAR(robot.truth().x, 0.003 * 55.0, 1e-12);
  for (int k = 0; k < 40; ++k) robot.Step(empty, 0.1);
  EXPECT_DOUBLE_EQ(robot.linear_velocity(), 0.75);
  robot.SetCommand(0.0, 10.0);  // 100 deg/s at most, 100 deg/s² ramp; linear speed ramps down
  robot.Step(empty, 0.1);
  EXPECT_NEAR(robot.angular_velocity(), 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(robot.linear_velocity(), 0.72, 1e-12);
  robot.SetCommand(std::nan(""), 0.0);  // a NaN command means stop
  for (int k = 0; k < 40; ++k) robot.Step(empty, 0.1);
  EXPECT_DOUBLE_EQ(robot.linear_velocity(), 0.0);
}

TEST(SimRobot, CollisionStopsAndIsCounted) {
  SimWorld world;
  Face wall;
  wall.segment = {{2.0, -5.0}, {2.0, 5.0}};
  wall.height = 2.0;
  world.AddFace(wall);
  // A 0.1 m ledge behind the start: it would stop a Pioneer (step height 0.02 m); a crawler climbs it.
  Face low = wall;
  low.segment = {{-2.0, -5.0}, {-2.0, 5.0}};
  low.height = 0.1;
  world.AddFace(low);
  SimRobot robot(RobotProfile::Pioneer3dx(), Pose2D(), NoDrift(), 1);
  robot.SetCommand(0.5, 0.0);
  std::size_t stopped_at = 0;
  for (std::size_t i = 0; i < 200 && stopped_at == 0; ++i) {
    if (robot.Step(world, 0.1).collided) stopped_at = i;
  }
  ASSERT_GT(stopped_at, 0u);
  EXPECT_EQ(robot.collisions(), 1u);
  EXPECT_DOUBLE_EQ(robot.linear_velocity(), 0.0);
  EXPECT_LE(robot.truth().x, 2.0 - 0.3);          // the footprint never enters the wall
  EXPECT_GT(robot.truth().x, 2.0 - 0.3 - 0.06);   // and it stopped within one step of touching
  // Turning on the spot and backing away are allowed.
  robot.SetCommand(0.0, 1.0);
  EXPECT_FALSE(robot.Step(world, 0.1).collided);
  robot.SetCommand(-0.5, 0.0);
  robot.Step(world, 0.1);
  EXPECT_FALSE(robot.Step(world, 0.1).collided);

  SimRobot crawler(RobotProfile::Crawler(), Pose2D(0.0, 0.0, M_PI), NoDrift(), 1);
  crawler.SetCommand(0.4, 0.0);
  for (int i = 0; i < 100; ++i) crawler.Step(world, 0.1);
  EXPECT_EQ(crawler.collisions(), 0u);  // climbs the 0.1 m ledge
  EXPECT_LT(crawler.truth().x, -2.5);
}

TEST(SimRobot, OdometryDriftMatchesItsClosedForm) {
  OdometryDrift drift = NoDrift();
  drift.scale_error = 0.05;
  drift.heading_bias_per_metre = 0.01;
  RobotProfile p = RobotProfile::Pioneer3dx();
  p.max_accel = 1000.0;
  const SimWorld empty;
  SimRobot robot(p, Pose2D(), drift, 1);
  robot.SetCommand(0.5, 0.0);
  for (int i = 0; i < 100; ++i) robot.Step(empty, 0.1);
  // 5 m straight; each step measures (1.05 d, 0.01 d): identical arcs compose into one arc.
  EXPECT_NEAR(robot.truth().x, 5.0, 1e-12);
  EXPECT_TRUE(test::IsNearly(robot.odom(), IntegrateArc(Pose2D(), {5.0 * 1.05, 0.05}), 1e-9));
}

}  // namespace
}  // namespace sar_slam::core
