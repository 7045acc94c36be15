#include "sar_slam/core/sensors/scan_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sar_slam::core {
namespace {

LaserScan Scan(double stamp, std::size_t beams) {
  LaserScan scan;
  scan.stamp = stamp;
  scan.frame_id = "base_laser";
  scan.angle_min = -1.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.02f;
  scan.range_max = 5.6f;
  scan.ranges.assign(beams, 1.0f);
  return scan;
}

TEST(ScanGate, KeepsTheFirstBeamCountAndRequiresIncreasingStamps) {
  ScanGate gate;
  EXPECT_EQ(gate.Check(Scan(10.0, 100)), ScanVerdict::kAccepted);
  gate.MarkUsed(10.0, Pose2D());
  EXPECT_EQ(gate.Check(Scan(10.0, 100)), ScanVerdict::kStampNotIncreasing);  // equal
  EXPECT_EQ(gate.Check(Scan(9.9, 100)), ScanVerdict::kStampNotIncreasing);   // older
  EXPECT_EQ(gate.Check(Scan(10.1, 99)), ScanVerdict::kBeamCountChanged);
  EXPECT_EQ(gate.Check(Scan(10.1, 100)), ScanVerdict::kAccepted);
  EXPECT_EQ(gate.beam_count(), 100u);
}

TEST(ScanGate, NonFiniteRangesPassAndABadHeaderDoesNotFixTheBeamCount) {
  ScanGate gate;
  LaserScan bad = Scan(1.0, 50);
  bad.range_max = 0.0f;
  EXPECT_EQ(gate.Check(bad), ScanVerdict::kInvalidHeader);
  EXPECT_EQ(gate.beam_count(), 0u);
  LaserScan rep117 = Scan(1.0, 60);
  rep117.ranges[0] = std::numeric_limits<float>::quiet_NaN();
  rep117.ranges[1] = std::numeric_limits<float>::infinity();
  rep117.ranges[2] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(gate.Check(rep117), ScanVerdict::kAccepted);
  EXPECT_EQ(gate.beam_count(), 60u);
}

// A blinded laser: every beam NaN, -inf or too close says nothing, and the scan is dropped; one
// usable beam (a hit or a no-return) is enough to keep it.
TEST(ScanGate, AScanWithoutAUsableBeamIsDropped) {
  ScanGate gate;
  LaserScan blind = Scan(1.0, 30);
  for (std::size_t i = 0; i < 30; ++i) {
    blind.ranges[i] = i % 3 == 0 ? std::numeric_limits<float>::quiet_NaN()
                      : i % 3 == 1 ? -std::numeric_limits<float>::infinity()
                                   : 0.01f;  // below range_min
  }
  const BeamCounts counts = CountBeams(blind);
  EXPECT_EQ(counts.invalid, 10u);
  EXPECT_EQ(counts.too_close, 20u);
  EXPECT_EQ(counts.usable(), 0u);
  EXPECT_EQ(gate.Check(blind), ScanVerdict::kNoUsableBeams);
  EXPECT_EQ(gate.beam_count(), 30u);  // its header was fine
  EXPECT_EQ(gate.beam_counts().invalid, 10u);  // the counts Check made, for the caller to report
  EXPECT_EQ(gate.beam_counts().too_close, 20u);
  LaserScan open = blind;
  open.ranges[4] = std::numeric_limits<float>::infinity();  // nothing within range_max there
  EXPECT_EQ(CountBeams(open).no_return, 1u);
  EXPECT_EQ(gate.Check(open), ScanVerdict::kAccepted);
  EXPECT_EQ(gate.beam_counts().no_return, 1u);
}

TEST(ScanGate, NamesItsVerdictsAsTheOfflineStatsDo) {
  EXPECT_STREQ(ToString(ScanVerdict::kInvalidHeader), "invalid_scan_header");
  EXPECT_STREQ(ToString(ScanVerdict::kBeamCountChanged), "beam_count_changed");
  EXPECT_STREQ(ToString(ScanVerdict::kStampNotIncreasing), "stamp_not_increasing");
  EXPECT_STREQ(ToString(ScanVerdict::kNoUsableBeams), "no_usable_beams");
  EXPECT_STREQ(ToString(ScanVerdict::kOdometryJump), "odometry_jump");
}

TEST(ScanGate, ResetForgetsBeamCountAndStamp) {
  ScanGate gate;
  ASSERT_EQ(gate.Check(Scan(5.0, 10)), ScanVerdict::kAccepted);
  gate.MarkUsed(5.0, Pose2D(1, 2, 0));
  Pose2D corrected;
  ASSERT_EQ(gate.CheckOdometry(5.1, Pose2D(900, 0, 0), &corrected), ScanVerdict::kOdometryJump);
  gate.Reset();
  EXPECT_EQ(gate.Check(Scan(1.0, 20)), ScanVerdict::kAccepted);
  EXPECT_EQ(gate.CheckOdometry(1.0, Pose2D(900, 0, 0), &corrected), ScanVerdict::kAccepted);
  EXPECT_EQ(corrected.x, 900.0);  // the correction is gone too
}

// A driver restart puts the odometry back at zero, a corrupt message throws it a kilometre: the
// scan there is dropped, and the odometry goes on from the last scan used, so the next scans'
// steps are the robot's own again.
TEST(ScanGate, AnOdometryJumpIsDroppedAndBridged) {
  ScanGate gate;
  Pose2D corrected;
  ASSERT_EQ(gate.CheckOdometry(0.0, Pose2D(10, 5, 0.5), &corrected), ScanVerdict::kAccepted);
  gate.MarkUsed(0.0, corrected);
  // 4.9 m in 0.1 s is under the 5 m step; 30 m after a 10 s gap is under 5 m/s.
  ASSERT_EQ(gate.CheckOdometry(0.1, Pose2D(10, 9.9, 0.5), &corrected), ScanVerdict::kAccepted);
  gate.MarkUsed(0.1, corrected);
  ASSERT_EQ(gate.CheckOdometry(10.1, Pose2D(10, 39.9, 0.5), &corrected), ScanVerdict::kAccepted);
  gate.MarkUsed(10.1, corrected);
  // A glitched message 1 km off: dropped, and the odometry continued from the last scan's pose.
  EXPECT_EQ(gate.CheckOdometry(10.2, Pose2D(1010, 39.9, 0.5), &corrected), ScanVerdict::kOdometryJump);
  EXPECT_NEAR(gate.last_jump(), 1000.0, 1e-9);
  EXPECT_NEAR(corrected.x, 10.0, 1e-9);
  EXPECT_NEAR(corrected.y, 39.9, 1e-9);
  // The next message is right again: a jump back, bridged too.
  EXPECT_EQ(gate.CheckOdometry(10.3, Pose2D(10.1, 39.9, 0.5), &corrected), ScanVerdict::kOdometryJump);
  // The driver restarts at zero, heading 0; the robot drives 0.2 m forward in its new frame.
  ASSERT_EQ(gate.CheckOdometry(10.4, Pose2D(0, 0, 0), &corrected), ScanVerdict::kOdometryJump);
  ASSERT_EQ(gate.CheckOdometry(10.5, Pose2D(0.2, 0, 0), &corrected), ScanVerdict::kAccepted);
  // The step goes on from the last scan used, (10, 39.9) facing 0.5 rad, along that heading.
  EXPECT_NEAR(corrected.x, 10.0 + 0.2 * std::cos(0.5), 1e-9);
  EXPECT_NEAR(corrected.y, 39.9 + 0.2 * std::sin(0.5), 1e-9);
  EXPECT_NEAR(corrected.theta, 0.5, 1e-9);
  const Pose2D expected_correction = Pose2D(10, 39.9, 0.5);  // last used * (restart pose)^-1
  EXPECT_NEAR(gate.odometry_correction().x, expected_correction.x, 1e-9);
  EXPECT_NEAR(gate.odometry_correction().theta, expected_correction.theta, 1e-9);
}

}  // namespace
}  // namespace sar_slam::core
