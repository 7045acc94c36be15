#include "sar_slam/core/io/tinyslam_log.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace sar_slam::core {
namespace {

using test::IsNearly;

constexpr double kDeg = M_PI / 180.0;

// A 707-field line: t_us, an ignored field, q1, q2, 21 ignored fields, 682 ranges (all 1000 mm
// except those given).
std::string Line(long t_us, long q1, long q2, const std::vector<std::pair<int, std::string>>& ranges = {}) {
  std::vector<std::string> r(682, "1000");
  for (const auto& [index, value] : ranges) r[static_cast<std::size_t>(index)] = value;
  std::string line = std::to_string(t_us) + " 14710 " + std::to_string(q1) + " " + std::to_string(q2);
  for (int i = 0; i < 21; ++i) line += " 0";
  for (const std::string& value : r) line += " " + value;
  return line + "\n";
}

OdometryScanLog Read(const std::string& text) {
  std::istringstream in(text);
  return ReadTinySlamLog(in);
}

TEST(ReadTinySlamLog, RangesAnglesAndMount) {
  const OdometryScanLog log =
      Read(Line(212387282, 29221, 25178, {{0, "0"}, {1, "7"}, {2, "19"}, {3, "20"}, {4, "1500"}, {681, "5537"}}));
  EXPECT_TRUE(log.skipped.issues().empty());
  ASSERT_EQ(log.scans.size(), 1u);
  const OdometryScan& scan = log.scans[0];
  EXPECT_DOUBLE_EQ(scan.stamp, 212.387282);
  EXPECT_TRUE(IsNearly(scan.odometry, Pose2D(), 0.0));  // the first line is the origin
  const std::vector<float>& r = scan.scan.ranges;
  ASSERT_EQ(r.size(), 682u);
  EXPECT_EQ(r[0], std::numeric_limits<float>::infinity());  // 0: no return
  EXPECT_TRUE(std::isnan(r[1]));                             // URG error codes
  EXPECT_TRUE(std::isnan(r[2]));
  EXPECT_EQ(r[3], 0.02f);                                    // 20 mm: the first measurement
  EXPECT_EQ(r[4], 1.5f);
  EXPECT_EQ(r[681], 5.537f);
  EXPECT_EQ(log.no_return_beams, 1u);
  EXPECT_EQ(log.invalid_beams, 2u);
  EXPECT_NEAR(scan.scan.angle_min, -120.0 * kDeg, 2e-7);  // float
  EXPECT_NEAR(scan.scan.angle_increment, 240.0 / 681.0 * kDeg, 1e-9);
  EXPECT_NEAR(scan.scan.AngleMax(), 120.0 * kDeg, 1e-5);
  EXPECT_EQ(scan.scan.range_min, 0.02f);
  EXPECT_EQ(scan.scan.range_max, 5.6f);
  EXPECT_TRUE(IsNearly(log.laser_mount, Pose2D(0.145, 0.0, 0.0), 1e-15));
}

TEST(ReadTinySlamLog, TicksThroughTheDiffDriveModel) {
  // One revolution of both wheels: straight 2 pi 0.077 m. Then half a revolution of the right
  // wheel only: the arc d = pi 0.077 / 2, dtheta = pi 0.077 / 0.33, of radius d / dtheta.
  const OdometryScanLog log = Read(Line(1000000, 100, 200) + Line(1100000, 2100, 2200) + Line(1200000, 2100, 3200));
  ASSERT_EQ(log.scans.size(), 3u);
  const double straight = 2.0 * M_PI * 0.077;
  EXPECT_TRUE(IsNearly(log.scans[1].odometry, Pose2D(straight, 0.0, 0.0), 1e-12));
  const double d = M_PI * 0.077 / 2.0;
  const double dtheta = M_PI * 0.077 / 0.33;
  const double radius = d / dtheta;  // 0.165: the left wheel stands still, the centre circles it
  EXPECT_NEAR(radius, 0.165, 1e-15);
  EXPECT_TRUE(IsNearly(log.scans[2].odometry,
                       Pose2D(straight + radius * std::sin(dtheta), radius * (1.0 - std::cos(dtheta)), dtheta), 1e-12));
  EXPECT_DOUBLE_EQ(log.scans[2].stamp, 1.2);
}

TEST(ReadTinySlamLog, MalformedLinesAreSkippedAndTicksStayCumulative) {
  std::string truncated = Line(1100000, 1100, 1100);
  truncated.resize(truncated.size() / 2);
  truncated += "\n";
  std::string text_tick = Line(1150000, 1500, 1500);
  text_tick.replace(text_tick.find(" 1500 1500 "), 11, " 1500 q2 ");
  std::string nan_range = Line(1160000, 1600, 1600, {{10, "nan"}});
  std::string text_range = Line(1170000, 1700, 1700, {{11, "12a"}});
  const OdometryScanLog log =
      Read(Line(1000000, 100, 100) + truncated + text_tick + nan_range + text_range + "\n" + Line(1200000, 2100, 2100) +
           Line(1300000, 2100, 2100) + "7 8 9\n");
  const std::vector<LineIssue>& issues = log.skipped.issues();
  ASSERT_EQ(issues.size(), 5u);
  EXPECT_EQ(issues[0].line, 2u);
  EXPECT_EQ(issues[0].problem, LineProblem::kTruncated);
  EXPECT_EQ(issues[1].message, "line 3: q2 (right ticks) (field 4) 'q2' is not an integer");
  EXPECT_EQ(issues[2].message, "line 4: range 11 (field 36) 'nan' is not finite");
  EXPECT_EQ(issues[3].message, "line 5: range 12 (field 37) '12a' is not a number");
  EXPECT_EQ(issues[4].message, "line 9: tinySLAM line is truncated: 3 fields, it needs 707");
  EXPECT_EQ(log.blank_lines, 1u);
  ASSERT_EQ(log.scans.size(), 3u);
  // The good line after the skipped ones integrates the whole tick step.
  EXPECT_TRUE(IsNearly(log.scans[1].odometry, Pose2D(2.0 * M_PI * 0.077, 0.0, 0.0), 1e-12));
  EXPECT_EQ(log.scans[1].line, 7u);
}

TEST(ReadTinySlamLog, ExtraFieldsAndOptions) {
  std::string extra = Line(1000000, 0, 0);
  extra.insert(extra.size() - 1, " 5");
  const OdometryScanLog log = Read(extra);
  ASSERT_EQ(log.skipped.issues().size(), 1u);
  EXPECT_EQ(log.skipped.issues()[0].message, "line 1: tinySLAM line has 708 fields, expected 707");
  TinySlamOptions options;
  options.axle_length = 0.0;
  EXPECT_FALSE(options.Validate().empty());
  std::istringstream in("");
  EXPECT_THROW(ReadTinySlamLog(in, options), std::invalid_argument);
  EXPECT_THROW(ReadTinySlamLogFile("/nonexistent/exp1.dat"), DatasetIoError);
}

}  // namespace
}  // namespace sar_slam::core
