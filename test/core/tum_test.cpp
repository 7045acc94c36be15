#include "sar_slam/core/io/tum.h"

#include "../support/datasets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace sar_slam::core {
namespace {

TEST(Tum, FormatsTheExactLine) {
  // theta = pi/2: q = (0, 0, sin(pi/4), cos(pi/4)); the two differ in the last digit as doubles.
  EXPECT_EQ(FormatTumLine({1000000000.123456, Pose2D(1.5, -2.25, M_PI / 2.0)}),
            "1000000000.123456 1.5 -2.25 0 0 0 0.7071067811865475 0.7071067811865476");
}

TEST(Tum, WritesZeroYawWithoutNegativeZeros) {
  // sin(-0.0) is -0.0; the file says 0.
  EXPECT_EQ(FormatTumLine({5.0, Pose2D(0.0, -0.0, -0.0)}), "5 0 0 0 0 0 0 1");
}

TEST(Tum, WritesMicrosecondStampsNearOneBillionSeconds) {
  // A double near 1e9 s resolves 2^-23 s (about 0.12 us): the six decimals come back exactly.
  EXPECT_EQ(FormatTumLine({1000000000.000001, Pose2D()}), "1000000000.000001 0 0 0 0 0 0 1");
  EXPECT_EQ(FormatTumLine({1700000000.999999, Pose2D()}), "1700000000.999999 0 0 0 0 0 0 1");
}

TEST(Tum, WriteThenReadIsExactForStampsAndPositions) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> position(-100.0, 100.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  Trajectory2D poses = {{0.0, Pose2D(0.0, 0.0, 0.0)},
                        {32.9068, Pose2D(0.600266, -0.0320327, -0.3546650010150832)},
                        {1000000000.000001, Pose2D(1e-12, -1e6, M_PI)},
                        {1700000000.999999, Pose2D(3.0, 4.0, -M_PI / 2.0)}};
  for (int i = 0; i < 50; ++i) {
    poses.push_back({1700000000.0 + i * 0.013579, Pose2D(position(prng), position(prng), angle(prng))});
  }
  std::stringstream file;
  WriteTum(file, poses);
  const TumReadResult read = ReadTum(file);

  EXPECT_TRUE(read.errors.empty());
  EXPECT_EQ(read.comment_lines, 1u);
  ASSERT_EQ(read.poses.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(read.poses[i].stamp, poses[i].stamp);
    EXPECT_EQ(read.poses[i].pose.x, poses[i].pose.x);
    EXPECT_EQ(read.poses[i].pose.y, poses[i].pose.y);
    // The yaw goes through sin, cos and atan2: a few ulp of pi.
    EXPECT_NEAR(AngleDiff(read.poses[i].pose.theta, poses[i].pose.theta), 0.0, 1e-15);
  }
}

TEST(Tum, ReportsMalformedLinesWithTheirNumbers) {
  std::istringstream file(
      "# stamp x y z qx qy qz qw\n"                               // 1
      "1 0 0 0 0 0 0 1\n"                                         // 2
      "   \t\n"                                                   // 3
      "2 0 0 0 0 0 1\n"                                           // 4: seven fields
      "3 a 0 0 0 0 0 1\n"                                         // 5: text in a number
      "4 0 0 0 0 0 0 2\n"                                         // 6: quaternion of norm 2
      "5 nan 0 0 0 0 0 1\n"                                       // 7: not finite
      "6 0 0 0 0 0 0 1.5e0x\n"                                    // 8: trailing text
      "7 1 2 0.5 0 0 0.7071067811865476 0.7071067811865476\r\n"   // 9: z dropped, CRLF
      "8 0 0 0 0 0 0 1 9\n");                                     // 10: nine fields
  const TumReadResult read = ReadTum(file);

  ASSERT_EQ(read.poses.size(), 2u);
  EXPECT_EQ(read.poses[0].stamp, 1.0);
  EXPECT_EQ(read.poses[0].pose.theta, 0.0);
  EXPECT_EQ(read.poses[1].stamp, 7.0);
  EXPECT_EQ(read.poses[1].pose.x, 1.0);
  EXPECT_EQ(read.poses[1].pose.y, 2.0);
  EXPECT_NEAR(read.poses[1].pose.theta, M_PI / 2.0, 1e-15);
  EXPECT_EQ(read.comment_lines, 1u);
  EXPECT_EQ(read.blank_lines, 1u);

  ASSERT_EQ(read.errors.size(), 6u);
  EXPECT_EQ(read.errors[0].line, 4u);
  EXPECT_EQ(read.errors[0].message, "line 4: expected 8 fields (stamp x y z qx qy qz qw), found 7");
  EXPECT_EQ(read.errors[1].line, 5u);
  EXPECT_EQ(read.errors[1].message, "line 5: field x 'a' is not a finite number");
  EXPECT_EQ(read.errors[2].line, 6u);
  EXPECT_EQ(read.errors[2].message, "line 6: quaternion (qx qy qz qw) has norm 2, not 1");
  EXPECT_EQ(read.errors[3].line, 7u);
  EXPECT_EQ(read.errors[3].message, "line 7: field x 'nan' is not a finite number");
  EXPECT_EQ(read.errors[4].line, 8u);
  EXPECT_EQ(read.errors[4].message, "line 8: field qw '1.5e0x' is not a finite number");
  EXPECT_EQ(read.errors[5].line, 10u);
  EXPECT_EQ(read.errors[5].message, "line 10: expected 8 fields (stamp x y z qx qy qz qw), found 9");
}

// A '#' starts a comment anywhere on a line: after a pose it annotates the pose, which is kept.
TEST(Tum, ACommentAfterAPoseIsIgnored) {
  std::istringstream file(
      "1 0 0 0 0 0 0 1  # start\n"
      "   # indented comment\n"
      "2 3 0 0 0 0 0 1#no space\n"
      "3 0 0 0 # cut short by a comment\n");
  const TumReadResult read = ReadTum(file);
  ASSERT_EQ(read.poses.size(), 2u);
  EXPECT_EQ(read.poses[1].pose.x, 3.0);
  EXPECT_EQ(read.comment_lines, 1u);
  ASSERT_EQ(read.errors.size(), 1u);
  EXPECT_EQ(read.errors[0].message, "line 4: expected 8 fields (stamp x y z qx qy qz qw), found 4");
}

TEST(Tum, ReadsTheYawOfARolledQuaternion) {
  // Yaw 0.5 after a roll of 0.3 (q = q_z(yaw) q_x(roll)): the planar reading keeps yaw only.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  std::ostringstream line;
  line.precision(17);
  line << "1 0 0 0 " << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  std::istringstream file(line.str());
  const TumReadResult read = ReadTum(file);
  ASSERT_EQ(read.poses.size(), 1u);
  EXPECT_NEAR(read.poses[0].pose.theta, 0.5, 1e-15);
}

TEST(Tum, RefusesToWriteANonFinitePose) {
  std::ostringstream file;
  const Trajectory2D poses = {{1.0, Pose2D()}, {2.0, Pose2D(std::nan(""), 0.0, 0.0)}};
  EXPECT_THROW(WriteTum(file, poses), TumIoError);
  EXPECT_EQ(file.str(), "");
}

TEST(Tum, FileErrorsNameThePath) {
  try {
    ReadTumFile("/nonexistent/trajectory.tum");
    FAIL() << "expected TumIoError";
  } catch (const TumIoError& error) {
    EXPECT_EQ(std::string(error.what()), "TUM: cannot open '/nonexistent/trajectory.tum'");
  }
  EXPECT_THROW(WriteTumFile("/nonexistent/trajectory.tum", {}), TumIoError);
}

TEST(Tum, WritesAndReadsAFile) {
  const std::string path = testing::TempDir() + "tum_test_round_trip.tum";
  const Trajectory2D poses = {{10.25, Pose2D(1.0, 2.0, 0.0)}, {10.5, Pose2D(-1.0, 0.5, 1.0)}};
  WriteTumFile(path, poses);
  const TumReadResult read = ReadTumFile(path);
  std::remove(path.c_str());
  ASSERT_EQ(read.poses.size(), 2u);
  EXPECT_EQ(read.poses[1].stamp, 10.5);
  EXPECT_EQ(read.poses[1].pose.x, -1.0);
  EXPECT_NEAR(read.poses[1].pose.theta, 1.0, 1e-15);
}

TEST(Tum, ReadsTheIntelReferenceTrajectory) {
  SAR_SLAM_REQUIRE_DATASET(path, "laser2d/radish/intel-reference.tum");
  const TumReadResult read = ReadTumFile(path);
  EXPECT_TRUE(read.errors.empty()) << read.errors.front().message;
  ASSERT_EQ(read.poses.size(), 910u);
  // First line: 32.906800 0.600266 -0.0320327 0 0 0 -0.176404537 0.984317753
  EXPECT_EQ(read.poses.front().stamp, 32.9068);
  EXPECT_EQ(read.poses.front().pose.x, 0.600266);
  EXPECT_EQ(read.poses.front().pose.y, -0.0320327);
  // 2 atan2(qz, qw) of the normalized quaternion.
  EXPECT_DOUBLE_EQ(read.poses.front().pose.theta, -0.3546650010150832);
  // Last line: 2683.770000 -0.596494 -0.101202 0 0 0 0.005964665 0.999982211
  EXPECT_EQ(read.poses.back().stamp, 2683.77);
  EXPECT_EQ(read.poses.back().pose.x, -0.596494);
  EXPECT_EQ(read.poses.back().pose.y, -0.101202);
}

}  // namespace
}  // namespace sar_slam::core
