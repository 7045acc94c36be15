#include "sar_slam/core/io/dpslam_log.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace sar_slam::core {
namespace {

using test::IsNearly;

OdometryScanLog Read(const std::string& text, const DpSlamReadOptions& options = {}) {
  std::istringstream in(text);
  return ReadDpSlamLog(in, options);
}

TEST(ReadDpSlamLog, PairsEachLaserWithTheOdometryBeforeItAndSynthesizesStamps) {
  DpSlamReadOptions options;
  options.rate_hz = 4.0;
  options.first_stamp = 10.0;
  options.max_range = 8.0;
  const OdometryScanLog log = Read(
      "Odometry 1 2 0.5 \n"
      "Laser 3 1.5 8.0 2.25\n"
      "Odometry -1 -2 4\n"
      "Laser 3 0.5 0.75 9\n",
      options);
  EXPECT_TRUE(log.skipped.issues().empty());
  EXPECT_EQ(log.lines_read, 4u);
  EXPECT_EQ(log.odometry_lines, 2u);
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.scans[0].line, 2u);
  EXPECT_DOUBLE_EQ(log.scans[0].stamp, 10.0);
  EXPECT_DOUBLE_EQ(log.scans[1].stamp, 10.25);
  EXPECT_DOUBLE_EQ(log.scans[1].scan.stamp, 10.25);
  EXPECT_TRUE(IsNearly(log.scans[0].odometry, Pose2D(1.0, 2.0, 0.5), 1e-15));
  EXPECT_TRUE(IsNearly(log.scans[1].odometry, Pose2D(-1.0, -2.0, 4.0 - 2.0 * M_PI), 1e-12));
  // n = 3 (odd): -90, 0, +90 deg. 8.0 and 9 are at or above the cap.
  const LaserScan& scan = log.scans[0].scan;
  EXPECT_EQ(scan.angle_min, static_cast<float>(-M_PI / 2.0));
  EXPECT_EQ(scan.angle_increment, static_cast<float>(M_PI / 2.0));
  EXPECT_EQ(scan.ranges, (std::vector<float>{1.5f, std::numeric_limits<float>::infinity(), 2.25f}));
  EXPECT_EQ(log.scans[1].scan.ranges[2], std::numeric_limits<float>::infinity());
  EXPECT_EQ(scan.range_max, 8.0f);
  EXPECT_EQ(log.no_return_beams, 2u);
  EXPECT_EQ(log.cap.source, CapSource::kOverride);
  EXPECT_TRUE(IsNearly(log.laser_mount, Pose2D(), 0.0));
}

TEST(ReadDpSlamLog, SkippedLinesAreReportedAndKeepTheirTimeSlot) {
  const OdometryScanLog log = Read(
      "Laser 3 1 2 3\n"           // 1: no odometry yet
      "Odometry 1 2\n"            // 2: truncated
      "Laser 3 1 2 3\n"           // 3: follows the malformed odometry
      "Odometry 1 2 0\n"          // 4
      "Laser 3 1 nan 3\n"         // 5: NaN
      "Odometry 1 2 0\n"          // 6
      "Laser 3 1 2\n"             // 7: a reading missing
      "Odometry 1 2 0 9\n"        // 8: extra field
      "Odometry 3 4 x\n"          // 9: text
      "Odometry 3 4 0\n"          // 10
      "Laser 2 1 2 3\n"           // 11: one reading too many
      "Laser x 1\n"               // 12: bad count
      "Scan 3 1 2 3\n"            // 13: unknown
      "Odometry 5 6 0\n"          // 14
      "Laser 3 4 5 6\n");         // 15: good, the 7th Laser line
  const std::vector<LineIssue>& issues = log.skipped.issues();
  ASSERT_EQ(issues.size(), 10u);
  EXPECT_EQ(issues[0].message, "line 1: Laser has no Odometry line before it");
  EXPECT_EQ(issues[0].problem, LineProblem::kLaserWithoutOdometry);
  EXPECT_EQ(issues[1].message, "line 2: Odometry is truncated: 3 fields, it needs 4 (Odometry x y theta)");
  EXPECT_EQ(issues[2].message, "line 3: Laser follows a malformed Odometry line");
  EXPECT_EQ(issues[3].message, "line 5: Laser reading 2 (field 4) 'nan' is not finite");
  EXPECT_EQ(issues[3].problem, LineProblem::kNonFinite);
  EXPECT_EQ(issues[4].message, "line 7: Laser declares 3 beams but carries 2 readings (truncated line)");
  EXPECT_EQ(issues[4].problem, LineProblem::kTruncated);
  EXPECT_EQ(issues[5].message, "line 8: Odometry has 5 fields, expected 4 (Odometry x y theta)");
  EXPECT_EQ(issues[6].message, "line 9: Odometry theta (field 4) 'x' is not a number");
  EXPECT_EQ(issues[7].message, "line 11: Laser declares 2 beams but carries 3 readings");
  EXPECT_EQ(issues[7].problem, LineProblem::kWrongBeamCount);
  EXPECT_EQ(issues[8].message, "line 12: Laser beam count 'x' is not a count in 1..100000");
  EXPECT_EQ(issues[9].message, "line 13: not a DP-SLAM line: the first field 'Scan' is neither Odometry nor Laser");
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.scans[0].line, 15u);
  // Seven Laser lines came before and including it: stamp 1 + 6 / 5 Hz.
  EXPECT_DOUBLE_EQ(log.scans[0].stamp, 1.0 + 6.0 / 5.0);
  EXPECT_TRUE(IsNearly(log.scans[0].odometry, Pose2D(5.0, 6.0, 0.0), 1e-15));
}

TEST(ReadDpSlamLog, OdometryIsUsedOnce) {
  const OdometryScanLog log = Read("Odometry 1 2 0\nLaser 1 1\nLaser 1 2\n");
  ASSERT_EQ(log.scans.size(), 1u);
  ASSERT_EQ(log.skipped.issues().size(), 1u);
  EXPECT_EQ(log.skipped.issues()[0].line, 3u);
}

TEST(ReadDpSlamLog, ValidatesOptions) {
  DpSlamReadOptions options;
  options.rate_hz = 0.0;
  EXPECT_EQ(options.Validate(), "rate_hz must be a positive number of scans per second");
  EXPECT_THROW(Read("", options), std::invalid_argument);
  options = DpSlamReadOptions();
  options.first_stamp = 0.0;
  EXPECT_EQ(options.Validate(), "first_stamp must be positive (ROS time 0 is unset)");
  EXPECT_THROW(ReadDpSlamLogFile("/nonexistent/loop5.log"), DatasetIoError);
}

}  // namespace
}  // namespace sar_slam::core
