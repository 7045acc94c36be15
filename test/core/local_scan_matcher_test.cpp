#include "sar_slam/core/dpslam/local_scan_matcher.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace sar_slam::core {
namespace {

// A drive through the demo office with a SICK LMS200 (181 beams) at 10 Hz: the scans every test
// here matches.
struct OfficeDrive {
  DriveOptions drive;
  std::vector<DriveFrame> frames;
};

OfficeDrive SickDriveThroughTheOffice() {
  const DemoScenario demo = OfficeLoopDemo();
  OfficeDrive out;
  out.drive.laser = LaserProfile::SickLms200(181);
  out.frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, out.drive);
  return out;
}

// Errors of 50 seeded pairs of scans of the demo office 1 s apart, the second predicted with an
// error of up to 0.15 m per axis and 0.08 rad, before and after matching.
struct CorrectionErrors {
  std::vector<double> before, after, heading_before, heading_after;
};

CorrectionErrors CorrectWrongPredictions(const LocalScanMatcherOptions& options) {
  const OfficeDrive office = SickDriveThroughTheOffice();
  const DriveOptions& drive = office.drive;
  const std::vector<DriveFrame>& frames = office.frames;
  std::mt19937 prng(42);
  std::uniform_int_distribution<std::size_t> pick(0, frames.size() - 12);
  std::uniform_real_distribution<double> linear(-0.15, 0.15), angular(-0.08, 0.08);
  CorrectionErrors errors;
  for (int trial = 0; trial < 50; ++trial) {
    LocalScanMatcher matcher(options);
    const std::size_t i = pick(prng);
    const DriveFrame &a = frames[i], &b = frames[i + 10];
    EXPECT_FALSE(matcher.Update(a.scan, drive.laser_mount, a.truth).accepted);  // an empty window
    const Pose2D predicted(b.truth.x + linear(prng), b.truth.y + linear(prng), b.truth.theta + angular(prng));
    const LocalMatchResult r = matcher.Update(b.scan, drive.laser_mount, predicted);
    EXPECT_TRUE(r.accepted) << "trial " << trial;
    EXPECT_EQ(matcher.window_size(), 2u);
    const Pose2D e0 = Between(b.truth, predicted), e1 = Between(b.truth, r.pose);
    errors.before.push_back(std::hypot(e0.x, e0.y));
    errors.after.push_back(std::hypot(e1.x, e1.y));
    errors.heading_before.push_back(std::abs(e0.theta));
    errors.heading_after.push_back(std::abs(e1.theta));
  }
  return errors;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// With a prior as wide as the errors (0.3 m / 0.3 rad) the matcher undoes most of each one.
// Measured: median position error 0.123 -> 0.017 m, heading 0.041 -> 0.002 rad, worst heading
// 0.6 deg; every position error smaller after but one, which stays within 0.1 mm of its 0.059 m
// (the field of 5 cm cells before 2026-12-24 gave 0.026 m and 0.003 rad, every error smaller).
// Along a featureless corridor the position stays as predicted (the prior), which is why this only
// corrects the particles' starting point.
TEST(LocalScanMatcher, CorrectsMostOfAWrongPredictionUnderAWidePrior) {
  LocalScanMatcherOptions options;
  options.prior_linear_sigma = 0.3;
  options.prior_angular_sigma = 0.3;
  const CorrectionErrors e = CorrectWrongPredictions(options);
  for (std::size_t trial = 0; trial < e.after.size(); ++trial) {
    EXPECT_LT(e.after[trial], e.before[trial] + 0.001) << "trial " << trial;
    EXPECT_LT(e.heading_after[trial], 1.5 * M_PI / 180.0) << "trial " << trial;
  }
  EXPECT_GT(Median(e.before), 0.1);
  EXPECT_LT(Median(e.after), 0.035);
  EXPECT_GT(Median(e.heading_before), 0.03);
  EXPECT_LT(Median(e.heading_after), 0.005);
}

// The default prior (0.15 m / 0.1 rad per step) trusts the wheels more, as the Radish logs ask
// (BENCHMARKS.md): it still takes out most of these errors, which are at the prior's own scale.
// Measured: median position error 0.123 -> 0.052 m, heading 0.041 -> 0.008 rad (the old field:
// 0.048 m, 0.007 rad).
TEST(LocalScanMatcher, CorrectsMostOfAWrongPredictionUnderTheDefaultPrior) {
  const CorrectionErrors e = CorrectWrongPredictions(LocalScanMatcherOptions{});
  EXPECT_LT(Median(e.after), 0.5 * Median(e.before));
  EXPECT_LT(Median(e.heading_after), 0.25 * Median(e.heading_before));
}

// The field is built by bands of rows, one per thread, and the search by headings: the thread count
// changes no bit of any result over a drive through the demo office with a growing window.
TEST(LocalScanMatcher, ThreadCountChangesNothing) {
  const OfficeDrive office = SickDriveThroughTheOffice();
  const DriveOptions& drive = office.drive;
  const std::vector<DriveFrame>& frames = office.frames;
  std::vector<LocalMatchResult> first;
  for (const int threads : {1, 2, 3}) {
    LocalScanMatcher matcher(LocalScanMatcherOptions{}, threads);
    std::size_t k = 0, accepted = 0;
    for (std::size_t i = 0; i < frames.size() && k < 40; i += 5, ++k) {
      const LocalMatchResult r = matcher.Update(frames[i].scan, drive.laser_mount, frames[i].odom, true);
      accepted += r.accepted ? 1 : 0;
      if (threads == 1) {
        first.push_back(r);
        continue;
      }
      SCOPED_TRACE(std::to_string(threads) + " threads, scan " + std::to_string(k));
      EXPECT_EQ(r.pose.x, first[k].pose.x);
      EXPECT_EQ(r.pose.y, first[k].pose.y);
      EXPECT_EQ(r.pose.theta, first[k].pose.theta);
      EXPECT_EQ(r.score, first[k].score);
      EXPECT_EQ(r.accepted, first[k].accepted);
      EXPECT_EQ(r.scan_top.x, first[k].scan_top.x);
      EXPECT_EQ(r.scan_top.theta, first[k].scan_top.theta);
      EXPECT_EQ(r.information, first[k].information);
    }
    EXPECT_GT(accepted, 30u);
  }
}

// How far the corrected pose follows a small error of the prediction: over 30 seeded pairs of
// scans of the demo office 1 s apart, the second predicted at the truth plus an offset of -2 to +2 cm
// along each axis or -0.004 to +0.004 rad in heading (one at a time), the least-squares slope of the
// corrected pose's error on that offset, per axis. A matcher that finds its objective's top gives
// the prior's pull alone; one that stops on a bump of its field near the grid pose it started
// from follows the prediction further.
struct PredictionFollowing {
  double x = 0.0, y = 0.0, theta = 0.0;
};

// `which` picks the pose of the result that is measured (the corrected pose, or the scan's own top).
PredictionFollowing FollowingOfThePrediction(const LocalScanMatcherOptions& options,
                                             Pose2D LocalMatchResult::*which = &LocalMatchResult::pose) {
  const OfficeDrive office = SickDriveThroughTheOffice();
  const DriveOptions& drive = office.drive;
  const std::vector<DriveFrame>& frames = office.frames;
  std::mt19937 prng(7);
  std::uniform_int_distribution<std::size_t> pick(0, frames.size() - 12);
  const double offsets[] = {-1.0, -0.5, 0.5, 1.0};
  double sxx[3] = {0, 0, 0}, sxy[3] = {0, 0, 0};
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t i = pick(prng);
    const DriveFrame &a = frames[i], &b = frames[i + 10];
    for (int axis = 0; axis < 3; ++axis) {
      const double scale = axis == 2 ? 0.004 : 0.02;
      for (const double f : offsets) {
        LocalScanMatcher matcher(options);
        matcher.Update(a.scan, drive.laser_mount, a.truth);
        const double d = f * scale;
        const Pose2D predicted(b.truth.x + (axis == 0 ? d : 0.0), b.truth.y + (axis == 1 ? d : 0.0),
                               b.truth.theta + (axis == 2 ? d : 0.0));
        const Pose2D r = matcher.Update(b.scan, drive.laser_mount, predicted, true).*which;
        const double e = axis == 0 ? r.x - b.truth.x : axis == 1 ? r.y - b.truth.y : NormalizeAngle(r.theta - b.truth.theta);
        sxx[axis] += d * d;
        sxy[axis] += d * e;
      }
    }
  }
  return {sxy[0] / sxx[0], sxy[1] / sxx[1], sxy[2] / sxx[2]};
}

// Without the prior (standard deviations of 100 m / 100 rad) the top of the objective is the scans'
// alone, so it must not move with the prediction the search starts from. Measured with the
// default field and search: slopes x -0.042, y -0.000, heading -0.022; the field and search before
// 2026-12-24 (5 cm cells, sigma 5 cm, steps 5 cm / 0.01 rad) gave 0.028 / -0.083 / 0.059.
TEST(LocalScanMatcher, FindsTheSameTopWhereverTheSearchStarts) {
  LocalScanMatcherOptions options;
  options.prior_linear_sigma = 100.0;
  options.prior_angular_sigma = 100.0;
  const PredictionFollowing f = FollowingOfThePrediction(options);
  EXPECT_LT(std::abs(f.x), 0.1);
  EXPECT_LT(std::abs(f.y), 0.1);
  EXPECT_LT(std::abs(f.theta), 0.1);
}

// With the default prior the corrected pose keeps part of a small prediction error: the objective
// is the beams' mean field value (a tempered likelihood) times the prior, so the prior pulls hard
// for errors this small. Measured with the defaults: x 0.60, y 0.41, heading 0.12; the old field
// and search (above) 0.73 / 0.74 / 0.17. The particles' own climb, against their own maps, takes
// out the rest.
TEST(LocalScanMatcher, KeepsPartOfASmallPredictionErrorUnderTheDefaultPrior) {
  const PredictionFollowing f = FollowingOfThePrediction(LocalScanMatcherOptions{});
  for (const double slope : {f.x, f.y, f.theta}) {
    EXPECT_GT(slope, 0.05);
    EXPECT_LT(slope, 0.9);
  }
}

// The scan's own top (LocalMatchResult::scan_top, what the odometry scale estimate reads) keeps
// far less of a prediction error than the corrected pose does: it is the top of the scan's
// objective alone, climbed from the corrected pose. The climb stops early on a flat objective, so
// some of the error stays: measured slopes x 0.154, y 0.030, heading 0.055 (the corrected pose:
// 0.60 / 0.41 / 0.12, above). The scale estimate needs only that no error gives no offset.
TEST(LocalScanMatcher, TheScanTopKeepsLittleOfThePredictionsError) {
  const PredictionFollowing f = FollowingOfThePrediction(LocalScanMatcherOptions{}, &LocalMatchResult::scan_top);
  const PredictionFollowing pose = FollowingOfThePrediction(LocalScanMatcherOptions{});
  EXPECT_LT(std::abs(f.x), 0.25);
  EXPECT_LT(std::abs(f.y), 0.1);
  EXPECT_LT(std::abs(f.theta), 0.1);
  EXPECT_LT(std::abs(f.x), pose.x / 2.0);
  EXPECT_LT(std::abs(f.y), pose.y / 2.0);
}

TEST(LocalScanMatcher, KeepsThePredictionWhenTheScanSeesNothing) {
  LocalScanMatcher matcher(LocalScanMatcherOptions{});
  LaserScan empty;
  empty.angle_increment = 0.01f;
  empty.range_min = 0.1f;
  empty.range_max = 30.0f;
  empty.ranges.assign(181, std::numeric_limits<float>::infinity());
  matcher.Update(empty, Pose2D(), Pose2D());
  const LocalMatchResult r = matcher.Update(empty, Pose2D(), Pose2D(1.0, 2.0, 0.3), true);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.information, Eigen::Matrix3d::Zero());
  EXPECT_EQ(r.scan_top.x, 1.0);
  EXPECT_EQ(r.pose.x, 1.0);
  EXPECT_EQ(r.pose.y, 2.0);
  EXPECT_EQ(r.pose.theta, 0.3);
}

TEST(LocalScanMatcher, RejectsBadOptions) {
  LocalScanMatcherOptions options;
  options.linear_step = 0.0;
  EXPECT_THROW(LocalScanMatcher{options}, std::invalid_argument);
}

}  // namespace
}  // namespace sar_slam::core
