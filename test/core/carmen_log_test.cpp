#include "sar_slam/core/io/carmen_log.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace sar_slam::core {
namespace {

using test::IsNearly;

constexpr double kDeg = M_PI / 180.0;
constexpr float kInf = std::numeric_limits<float>::infinity();

CarmenLog Read(const std::string& text, const CarmenReadOptions& options = {}) {
  std::istringstream in(text);
  return ReadCarmenLog(in, options);
}

CarmenReadOptions Cap(double max_range) {
  CarmenReadOptions options;
  options.max_range = max_range;
  return options;
}

// An FLASER line with the given readings, laser pose (1, 2, 0.5), odometry (3, 4, -0.25).
std::string Flaser(const std::string& readings, std::size_t n, const std::string& stamp = "12.5") {
  return "FLASER " + std::to_string(n) + " " + readings + " 1 2 0.5 3 4 -0.25 " + stamp + " pippo " + stamp + "\n";
}

// ---- beam-angle convention (../shared/datasets/README.md) -----------------------------------------

TEST(CarmenBeamGeometry, EvenCountsStopOneStepShortOfPlus90) {
  for (std::size_t n : {180u, 360u}) {
    const BeamGeometry geometry = CarmenBeamGeometry(n);
    EXPECT_DOUBLE_EQ(geometry.angle_min, -M_PI / 2.0) << n;
    EXPECT_DOUBLE_EQ(geometry.angle_increment, M_PI / static_cast<double>(n)) << n;
    const double last = geometry.angle_min + static_cast<double>(n - 1) * geometry.angle_increment;
    EXPECT_NEAR(last, M_PI / 2.0 - M_PI / static_cast<double>(n), 1e-12) << n;
  }
  EXPECT_NEAR(CarmenBeamGeometry(180).angle_increment, 1.0 * kDeg, 1e-15);
  EXPECT_NEAR(CarmenBeamGeometry(360).angle_increment, 0.5 * kDeg, 1e-15);
}

TEST(CarmenBeamGeometry, OddCountsSpanMinus90ToPlus90) {
  for (std::size_t n : {181u, 361u}) {
    const BeamGeometry geometry = CarmenBeamGeometry(n);
    EXPECT_DOUBLE_EQ(geometry.angle_min, -M_PI / 2.0) << n;
    EXPECT_DOUBLE_EQ(geometry.angle_increment, M_PI / static_cast<double>(n - 1)) << n;
    const double last = geometry.angle_min + static_cast<double>(n - 1) * geometry.angle_increment;
    EXPECT_NEAR(last, M_PI / 2.0, 1e-12) << n;
    // The middle beam looks straight ahead.
    EXPECT_NEAR(geometry.angle_min + static_cast<double>((n - 1) / 2) * geometry.angle_increment, 0.0, 1e-12) << n;
  }
  EXPECT_NEAR(CarmenBeamGeometry(181).angle_increment, 1.0 * kDeg, 1e-15);
  EXPECT_NEAR(CarmenBeamGeometry(361).angle_increment, 0.5 * kDeg, 1e-15);
}

TEST(CarmenBeamGeometry, DegenerateCounts) {
  EXPECT_THROW(CarmenBeamGeometry(0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(CarmenBeamGeometry(1).angle_min, -M_PI / 2.0);
  EXPECT_DOUBLE_EQ(CarmenBeamGeometry(1).angle_increment, 0.0);
  EXPECT_DOUBLE_EQ(CarmenBeamGeometry(2).angle_increment, M_PI / 2.0);  // -90 and 0 deg
}

// ---- well-formed lines ------------------------------------------------------------------------------

TEST(ReadCarmenLog, FlaserFieldsAnglesAndCap) {
  // n = 4 (even): beams at -90, -45, 0, +45 deg. 81.83 is the cap: no return.
  const CarmenLog log = Read(Flaser("1.5 2.25 81.83 0.5", 4), Cap(81.83));
  ASSERT_EQ(log.lasers.size(), 1u);
  EXPECT_TRUE(log.summary.skipped.issues().empty());
  const CarmenLaser& laser = log.lasers[0];
  EXPECT_EQ(laser.type, CarmenLaserType::kFlaser);
  EXPECT_EQ(laser.type_name, "FLASER");
  EXPECT_EQ(laser.laser_number, 1);
  EXPECT_EQ(laser.line, 1u);
  EXPECT_DOUBLE_EQ(laser.stamp, 12.5);
  EXPECT_DOUBLE_EQ(laser.scan.stamp, 12.5);
  EXPECT_TRUE(laser.has_poses);
  EXPECT_TRUE(IsNearly(laser.laser_pose, Pose2D(1.0, 2.0, 0.5), 1e-15));
  EXPECT_TRUE(IsNearly(laser.odometry, Pose2D(3.0, 4.0, -0.25), 1e-15));
  ASSERT_EQ(laser.scan.ranges.size(), 4u);
  EXPECT_EQ(laser.scan.ranges[0], 1.5f);
  EXPECT_EQ(laser.scan.ranges[1], 2.25f);
  EXPECT_EQ(laser.scan.ranges[2], kInf);
  EXPECT_EQ(laser.scan.ranges[3], 0.5f);
  EXPECT_EQ(laser.no_return_beams, 1u);
  EXPECT_EQ(laser.scan.angle_min, static_cast<float>(-M_PI / 2.0));
  EXPECT_EQ(laser.scan.angle_increment, static_cast<float>(M_PI / 4.0));
  EXPECT_NEAR(laser.scan.BeamAngle(1), -45.0 * kDeg, 1e-7);
  EXPECT_NEAR(laser.scan.AngleMax(), 45.0 * kDeg, 1e-7);
  EXPECT_EQ(laser.scan.range_min, 0.0f);
  EXPECT_EQ(laser.scan.range_max, 81.83f);
  EXPECT_EQ(laser.scan.frame_id, "");
  EXPECT_EQ(log.summary.records.at("FLASER"), 1u);
  EXPECT_EQ(log.summary.cap.source, CapSource::kOverride);
  EXPECT_EQ(log.summary.no_return_beams, 1u);
}

TEST(ReadCarmenLog, OddBeamCountEndsAtPlus90) {
  const CarmenLog log = Read(Flaser("1 2 3 4 5", 5));
  ASSERT_EQ(log.lasers.size(), 1u);
  const LaserScan& scan = log.lasers[0].scan;
  EXPECT_NEAR(scan.BeamAngle(2), 0.0, 1e-7);
  EXPECT_NEAR(scan.AngleMax(), M_PI / 2.0, 1e-6);
  // No cap in so small a log: every reading is a measurement, range_max is the largest reading.
  EXPECT_EQ(log.summary.cap.source, CapSource::kNone);
  EXPECT_EQ(scan.ranges[4], 5.0f);
  EXPECT_EQ(scan.range_max, 5.0f);
}

TEST(ReadCarmenLog, AReadingAboveTheCapIsAlsoNoReturnAndJustBelowIsAHit) {
  const CarmenLog log = Read(Flaser("49.99 50 50.01 0.2", 4), Cap(50.0));
  ASSERT_EQ(log.lasers.size(), 1u);
  const std::vector<float>& ranges = log.lasers[0].scan.ranges;
  EXPECT_EQ(ranges[0], 49.99f);
  EXPECT_EQ(ranges[1], kInf);
  EXPECT_EQ(ranges[2], kInf);
  EXPECT_EQ(ranges[3], 0.2f);
}

TEST(ReadCarmenLog, DetectsTheCapOfALog) {
  // 10 lines x one reading at 50: the cap (min_count 10). 12.3 varies and stays a measurement.
  std::string text;
  for (int i = 0; i < 10; ++i) text += Flaser("50 12.3" + std::to_string(i) + " 3 4", 4, std::to_string(10 + i));
  const CarmenLog log = Read(text);
  EXPECT_EQ(log.summary.cap.source, CapSource::kDetected);
  EXPECT_DOUBLE_EQ(log.summary.cap.value, 50.0);
  EXPECT_EQ(log.summary.cap.occurrences, 10u);
  EXPECT_EQ(log.summary.no_return_beams, 10u);
  ASSERT_EQ(log.lasers.size(), 10u);
  EXPECT_EQ(log.lasers[3].scan.ranges[0], kInf);
  EXPECT_EQ(log.lasers[3].scan.ranges[1], 12.33f);
  EXPECT_EQ(log.lasers[3].scan.range_max, 50.0f);
  EXPECT_DOUBLE_EQ(log.summary.largest_reading, 50.0);
  EXPECT_EQ(log.summary.largest_reading_count, 10u);

  // Nine are not enough: no cap, the 50 m readings are measurements.
  const CarmenLog nine = Read(text.substr(text.find('\n') + 1));
  EXPECT_EQ(nine.summary.cap.source, CapSource::kNone);
  EXPECT_EQ(nine.lasers[0].scan.ranges[0], 50.0f);
}

TEST(ReadCarmenLog, OldFormatWithoutHostAndOtherMessages) {
  const std::string text =
      "# message formats defined: PARAM SYNC ODOM FLASER\n"
      "\n"
      "PARAM robot_frontlaser_offset 0.78 nohost 0\n"
      "PARAM robot_use_laser on\n"
      "ODOM 1 2 3.5 0.4 -0.1 0 7.25 nohost 7.25\n"
      "ODOM 1 2 0 0 0 0 0 pippo 0\n"
      "FLASER 2 1 2 0 0 0 0 0 0 8.5\r\n"
      "RLASER 2 3 4 5 5 3.14159 5 5 3.14159 9.5 host 9.5\n"
      "TRUEPOS 1 2 0.1 1.1 2.1 0.2 10.5 host 10.5\n"
      "NEFF 15\n"
      "SYNC tag\n"
      "NEFF 14.8\n";
  const CarmenLog log = Read(text);
  EXPECT_TRUE(log.summary.skipped.issues().empty()) << log.summary.skipped.issues()[0].message;
  EXPECT_EQ(log.summary.lines_read, 12u);
  EXPECT_EQ(log.summary.comment_lines, 1u);
  EXPECT_EQ(log.summary.blank_lines, 1u);
  EXPECT_EQ(log.summary.records.at("PARAM"), 2u);
  EXPECT_EQ(log.summary.records.at("ODOM"), 2u);
  EXPECT_EQ(log.summary.records.at("FLASER"), 1u);
  EXPECT_EQ(log.summary.records.at("RLASER"), 1u);
  EXPECT_EQ(log.summary.records.at("TRUEPOS"), 1u);
  EXPECT_EQ(log.summary.unused_types.at("NEFF"), 2u);
  EXPECT_EQ(log.summary.unused_types.at("SYNC"), 1u);

  EXPECT_EQ(log.Param("robot_use_laser"), std::optional<std::string>("on"));
  EXPECT_EQ(log.NumericParam("robot_frontlaser_offset"), std::optional<double>(0.78));
  EXPECT_EQ(log.NumericParam("robot_rearlaser_offset"), std::nullopt);
  EXPECT_THROW(log.NumericParam("robot_use_laser"), std::invalid_argument);

  ASSERT_EQ(log.odometry.size(), 2u);
  EXPECT_EQ(log.odometry[0].line, 5u);
  EXPECT_DOUBLE_EQ(log.odometry[0].stamp, 7.25);
  EXPECT_TRUE(IsNearly(log.odometry[0].pose, Pose2D(1.0, 2.0, 3.5 - 2.0 * M_PI), 1e-12));  // wrapped
  EXPECT_DOUBLE_EQ(log.odometry[0].translational_velocity, 0.4);
  EXPECT_DOUBLE_EQ(log.odometry[0].rotational_velocity, -0.1);
  EXPECT_DOUBLE_EQ(log.odometry[1].stamp, 0.0);  // zero stamps are returned; callers skip them

  ASSERT_EQ(log.lasers.size(), 2u);
  EXPECT_DOUBLE_EQ(log.lasers[0].stamp, 8.5);
  EXPECT_EQ(log.lasers[1].type, CarmenLaserType::kRlaser);
  EXPECT_EQ(log.lasers[1].laser_number, 2);
  EXPECT_EQ(log.lasers[1].line, 8u);

  ASSERT_EQ(log.true_poses.size(), 1u);
  EXPECT_TRUE(IsNearly(log.true_poses[0].true_pose, Pose2D(1.0, 2.0, 0.1), 1e-15));
  EXPECT_TRUE(IsNearly(log.true_poses[0].odometry, Pose2D(1.1, 2.1, 0.2), 1e-15));
  EXPECT_DOUBLE_EQ(log.true_poses[0].stamp, 10.5);
}

TEST(ReadCarmenLog, RawLaserAndRobotLaserUseTheirOwnAnglesAndMaxRange) {
  // RAWLASER1: type 0, start -1.5, fov 3, resolution 1.5, max_range 8, accuracy 0.01, mode 0;
  // 3 beams, 3 remissions.
  // ROBOTLASER1: the same header, 2 beams, no remissions, laser pose, robot pose, 5 more numbers.
  const std::string text =
      "RAWLASER1 0 -1.5 3 1.5 8 0.01 0 3 1 8 9 3 10 20 30 5.5 host 5.5\n"
      "ROBOTLASER1 0 -1 2 2 4 0.01 0 2 3.5 4 0 1 2 0.3 0.9 1.9 0.3 0.5 0.1 0 0 0 6.5 host 6.5\n"
      "RAWLASER3 0 -1 2 2 4 0.01 0 2 1 2 0 6.75 host 6.75\n";
  const CarmenLog log = Read(text);
  EXPECT_TRUE(log.summary.skipped.issues().empty()) << log.summary.skipped.issues()[0].message;
  ASSERT_EQ(log.lasers.size(), 3u);
  const CarmenLaser& raw = log.lasers[0];
  EXPECT_EQ(raw.type, CarmenLaserType::kRawLaser);
  EXPECT_FALSE(raw.has_poses);
  EXPECT_EQ(raw.scan.angle_min, -1.5f);
  EXPECT_EQ(raw.scan.angle_increment, 1.5f);
  EXPECT_EQ(raw.scan.range_max, 8.0f);
  ASSERT_EQ(raw.scan.ranges.size(), 3u);
  EXPECT_EQ(raw.scan.ranges[0], 1.0f);
  EXPECT_EQ(raw.scan.ranges[1], kInf);  // at max_range
  EXPECT_EQ(raw.scan.ranges[2], kInf);  // above it
  EXPECT_EQ(raw.scan.intensities, (std::vector<float>{10.0f, 20.0f, 30.0f}));
  EXPECT_DOUBLE_EQ(raw.stamp, 5.5);

  const CarmenLaser& robot = log.lasers[1];
  EXPECT_EQ(robot.type, CarmenLaserType::kRobotLaser);
  EXPECT_EQ(robot.laser_number, 1);
  EXPECT_TRUE(robot.has_poses);
  EXPECT_TRUE(IsNearly(robot.laser_pose, Pose2D(1.0, 2.0, 0.3), 1e-15));
  EXPECT_TRUE(IsNearly(robot.odometry, Pose2D(0.9, 1.9, 0.3), 1e-15));
  EXPECT_EQ(robot.scan.ranges, (std::vector<float>{3.5f, kInf}));
  EXPECT_TRUE(robot.scan.intensities.empty());
  EXPECT_DOUBLE_EQ(robot.stamp, 6.5);

  EXPECT_EQ(log.lasers[2].laser_number, 3);
}

// ---- malformed input: reported with line and reason, skipped, never a crash -----------------------

struct Malformed {
  const char* name;
  std::string line;
  LineProblem problem;
  const char* message;  // expected text after "line 2: "
};

class MalformedCarmenLine : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedCarmenLine, IsReportedAndSkipped) {
  const Malformed& c = GetParam();
  // A good line before and after: the bad one must not disturb them.
  const std::string text = Flaser("1 2 3 4", 4, "1") + c.line + "\n" + Flaser("5 6 7 8", 4, "2");
  const CarmenLog log = Read(text);
  ASSERT_EQ(log.summary.skipped.issues().size(), 1u);
  const LineIssue& issue = log.summary.skipped.issues()[0];
  EXPECT_EQ(issue.line, 2u);
  EXPECT_EQ(issue.problem, c.problem) << issue.message;
  EXPECT_EQ(issue.message, std::string("line 2: ") + c.message);
  EXPECT_EQ(log.summary.skipped.count(c.problem), 1u);
  ASSERT_EQ(log.lasers.size(), 2u);
  EXPECT_EQ(log.lasers[1].line, 3u);
  EXPECT_EQ(log.lasers[1].scan.ranges[3], 8.0f);
  EXPECT_EQ(log.summary.lines_read, 3u);
}

const std::string kTail = " 1 2 0.5 3 4 -0.25 12.5 pippo 12.5";

INSTANTIATE_TEST_SUITE_P(
    EveryCase, MalformedCarmenLine,
    ::testing::Values(
        Malformed{"TruncatedInTheReadings", "FLASER 4 1 2", LineProblem::kTruncated,
                  "FLASER is truncated: 4 fields, 4 beams need 15 fields (13 without host and logger stamp)"},
        Malformed{"TruncatedAfterTheHost", "FLASER 4 1 2 3 4 1 2 0.5 3 4 -0.25 12.5 pippo", LineProblem::kTruncated,
                  "FLASER is truncated: it ends after the host name, the logger timestamp is missing"},
        Malformed{"OneReadingMissing", "FLASER 4 1 2 3" + kTail, LineProblem::kWrongBeamCount,
                  "FLASER declares 4 beams but carries 3 readings"},
        Malformed{"OneReadingTooMany", "FLASER 4 1 2 3 4 5" + kTail, LineProblem::kWrongBeamCount,
                  "FLASER declares 4 beams but carries 5 readings"},
        Malformed{"NaNReading", "FLASER 4 1 nan 3 4" + kTail, LineProblem::kNonFinite,
                  "FLASER reading 2 (field 4) 'nan' is not finite"},
        Malformed{"InfReading", "FLASER 4 1 2 inf 4" + kTail, LineProblem::kNonFinite,
                  "FLASER reading 3 (field 5) 'inf' is not finite"},
        Malformed{"TextReading", "FLASER 4 1 2 3 abc" + kTail, LineProblem::kTextInNumberField,
                  "FLASER reading 4 (field 6) 'abc' is not a number"},
        Malformed{"NumberWithTrailingText", "FLASER 4 1.5x 2 3 4" + kTail, LineProblem::kTextInNumberField,
                  "FLASER reading 1 (field 3) '1.5x' is not a number"},
        Malformed{"TextInThePose", "FLASER 4 1 2 3 4 1 2 0.5 3 y -0.25 12.5 pippo 12.5",
                  LineProblem::kTextInNumberField, "FLASER odom_y (field 11) 'y' is not a number"},
        Malformed{"TextInTheStamp", "FLASER 4 1 2 3 4 1 2 0.5 3 4 -0.25 12:30 pippo 12.5",
                  LineProblem::kTextInNumberField, "FLASER timestamp (field 13) '12:30' is not a number"},
        Malformed{"NaNStamp", "FLASER 4 1 2 3 4 1 2 0.5 3 4 -0.25 NaN pippo 12.5", LineProblem::kNonFinite,
                  "FLASER timestamp (field 13) 'NaN' is not finite"},
        Malformed{"OverflowingNumber", "FLASER 4 1e999 2 3 4" + kTail, LineProblem::kTextInNumberField,
                  "FLASER reading 1 (field 3) '1e999' is out of range"},
        Malformed{"TextBeamCount", "FLASER four 1 2 3 4" + kTail, LineProblem::kBadCount,
                  "FLASER beam count (field 2) 'four' is not a count"},
        Malformed{"FractionalBeamCount", "FLASER 4.5 1 2 3 4" + kTail, LineProblem::kBadCount,
                  "FLASER beam count (field 2) '4.5' is not a count"},
        Malformed{"NegativeBeamCount", "FLASER -4 1 2 3 4" + kTail, LineProblem::kBadCount,
                  "FLASER beam count (field 2) '-4' is negative"},
        Malformed{"ZeroBeams", "FLASER 0" + kTail, LineProblem::kBadCount, "FLASER declares 0 beams"},
        Malformed{"HugeBeamCount", "FLASER 1000000000 1 2", LineProblem::kBadCount,
                  "FLASER beam count (field 2) '1000000000' exceeds 100000"},
        Malformed{"NoBeamCount", "FLASER", LineProblem::kTruncated, "FLASER is truncated: no beam count"},
        Malformed{"OdomTruncated", "ODOM 1 2 3 0 0", LineProblem::kTruncated,
                  "ODOM is truncated: 6 fields, it needs 10 fields (8 without host and logger stamp)"},
        Malformed{"OdomExtraFields", "ODOM 1 2 3 0 0 0 5 host 5 6 7", LineProblem::kExtraFields,
                  "ODOM has 12 fields; 10 fields (8 without host and logger stamp) expected"},
        Malformed{"OdomNaN", "ODOM 1 nan 3 0 0 0 5 host 5", LineProblem::kNonFinite,
                  "ODOM y (field 3) 'nan' is not finite"},
        Malformed{"TrueposText", "TRUEPOS 1 2 3 4 5 six 7 host 7", LineProblem::kTextInNumberField,
                  "TRUEPOS odom_theta (field 7) 'six' is not a number"},
        Malformed{"ParamWithoutValue", "PARAM robot_frontlaser_offset", LineProblem::kTruncated,
                  "PARAM is truncated: it needs a name and a value"},
        Malformed{"RawLaserTruncated", "RAWLASER1 0 -1.5 3 1.5", LineProblem::kTruncated,
                  "RAWLASER1 is truncated: 5 fields, the beam count is field 9"},
        Malformed{"RawLaserZeroResolution", "RAWLASER1 0 -1.5 3 0 8 0.01 0 1 1 0 5.5 host 5.5",
                  LineProblem::kBadCount, "RAWLASER1 angular_resolution '0' is not positive"},
        Malformed{"NotAMessage", "12.5 3 4", LineProblem::kUnknownLine,
                  "not a CARMEN message: the first field '12.5' is not a message name"},
        Malformed{"LowerCaseWord", "flaser 4 1 2 3 4" + kTail, LineProblem::kUnknownLine,
                  "not a CARMEN message: the first field 'flaser' is not a message name"}),
    [](const ::testing::TestParamInfo<Malformed>& info) { return std::string(info.param.name); });

// A log cut off while it was written: the last line, "... 720.495 pippo 720.495" cut to "... 720",
// still has the layout of a line without the host name, and would be read with stamp 720. A last
// line without a newline is skipped as truncated.
TEST(ReadCarmenLog, ALastLineWithoutANewlineIsTruncated) {
  std::string cut = Flaser("5 6 7 8", 4, "720.495");
  cut = cut.substr(0, cut.find(" 720.495")) + " 720";
  const CarmenLog log = Read(Flaser("1 2 3 4", 4, "1") + cut);
  ASSERT_EQ(log.lasers.size(), 1u);
  ASSERT_EQ(log.summary.skipped.issues().size(), 1u);
  EXPECT_EQ(log.summary.skipped.issues()[0].line, 2u);
  EXPECT_EQ(log.summary.skipped.issues()[0].problem, LineProblem::kTruncated);
  EXPECT_NE(log.summary.skipped.issues()[0].message.find("no newline"), std::string::npos);
  // With its newline the same text is whole.
  EXPECT_EQ(Read(Flaser("1 2 3 4", 4, "1") + Flaser("5 6 7 8", 4, "2")).lasers.size(), 2u);
}

TEST(ReadCarmenLog, CountsEveryReason) {
  const std::string text = "FLASER 4 1 2\nFLASER 4 1 2\nODOM 1 nan 3 0 0 0 5 host 5\nGARBAGE\n";
  const CarmenLog log = Read(text);
  EXPECT_EQ(log.summary.skipped.total(), 3u);
  EXPECT_EQ(log.summary.skipped.count(LineProblem::kTruncated), 2u);
  EXPECT_EQ(log.summary.skipped.count(LineProblem::kNonFinite), 1u);
  EXPECT_EQ(log.summary.unused_types.at("GARBAGE"), 1u);  // an upper-case word is a message name
  EXPECT_TRUE(log.summary.records.empty());
}

TEST(ReadCarmenLog, RejectsABadOverrideAndAMissingFile) {
  std::istringstream in("");
  EXPECT_THROW(ReadCarmenLog(in, Cap(0.0)), std::invalid_argument);
  EXPECT_THROW(ReadCarmenLog(in, Cap(std::nan(""))), std::invalid_argument);
  EXPECT_THROW(ReadCarmenLogFile("/nonexistent/x.log"), CarmenIoError);
}

TEST(ReadCarmenLog, EmptyInput) {
  const CarmenLog log = Read("");
  EXPECT_EQ(log.summary.lines_read, 0u);
  EXPECT_TRUE(log.lasers.empty());
  EXPECT_EQ(log.summary.cap.source, CapSource::kNone);
}

}  // namespace
}  // namespace sar_slam::core
