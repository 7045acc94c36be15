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

// Errors of 50 seeded pairs of scans of the demo office 1 s apart, the second predicted with an
// error of up to 0.15 m per axis and 0.08 rad, before and after matching.
struct CorrectionErrors {
  std::vector<double> before, after, heading_before, heading_after;
};

CorrectionErrors CorrectWrongPredictions(const LocalScanMatcherOptions& options) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.laser = LaserProfile::SickLms200(181);
  const std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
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
// Measured: median position error 0.122 -> 0.026 m, heading 0.040 -> 0.003 rad, every position
// error smaller after, worst heading 0.7 deg. The residual centimetres are the field's 5 cm cells
// and the simulated range noise; along a featureless corridor the position stays as predicted (the
// prior), which is why this only corrects the particles' starting point.
TEST(LocalScanMatcher, CorrectsMostOfAWrongPredictionUnderAWidePrior) {
  LocalScanMatcherOptions options;
  options.prior_linear_sigma = 0.3;
  options.prior_angular_sigma = 0.3;
  const CorrectionErrors e = CorrectWrongPredictions(options);
  for (std::size_t trial = 0; trial < e.after.size(); ++trial) {
    EXPECT_LT(e.after[trial], e.before[trial]) << "trial " << trial;
    EXPECT_LT(e.heading_after[trial], 1.5 * M_PI / 180.0) << "trial " << trial;
  }
  EXPECT_GT(Median(e.before), 0.1);
  EXPECT_LT(Median(e.after), 0.035);
  EXPECT_GT(Median(e.heading_before), 0.03);
  EXPECT_LT(Median(e.heading_after), 0.005);
}

// The default prior (0.15 m / 0.1 rad per step) trusts the wheels more, as the Radish logs ask
// (BENCHMARKS.md): it still takes out most of these errors, which are at the prior's own scale.
// Measured: median position error 0.122 -> 0.048 m, heading 0.040 -> 0.007 rad.
TEST(LocalScanMatcher, CorrectsMostOfAWrongPredictionUnderTheDefaultPrior) {
  const CorrectionErrors e = CorrectWrongPredictions(LocalScanMatcherOptions{});
  EXPECT_LT(Median(e.after), 0.5 * Median(e.before));
  EXPECT_LT(Median(e.heading_after), 0.25 * Median(e.heading_before));
}

// The field is built by bands of rows, one per thread, and the search by headings: the thread count
// changes no bit of any result over a drive through the demo office with a growing window.
TEST(LocalScanMatcher, ThreadCountChangesNothing) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.laser = LaserProfile::SickLms200(181);
  const std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  std::vector<LocalMatchResult> first;
  for (const int threads : {1, 2, 3}) {
    LocalScanMatcher matcher(LocalScanMatcherOptions{}, threads);
    std::size_t k = 0, accepted = 0;
    for (std::size_t i = 0; i < frames.size() && k < 40; i += 5, ++k) {
      const LocalMatchResult r = matcher.Update(frames[i].scan, drive.laser_mount, frames[i].odom);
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
    }
    EXPECT_GT(accepted, 30u);
  }
}

TEST(LocalScanMatcher, KeepsThePredictionWhenTheScanSeesNothing) {
  LocalScanMatcher matcher(LocalScanMatcherOptions{});
  LaserScan empty;
  empty.angle_increment = 0.01f;
  empty.range_min = 0.1f;
  empty.range_max = 30.0f;
  empty.ranges.assign(181, std::numeric_limits<float>::infinity());
  matcher.Update(empty, Pose2D(), Pose2D());
  const LocalMatchResult r = matcher.Update(empty, Pose2D(), Pose2D(1.0, 2.0, 0.3));
  EXPECT_FALSE(r.accepted);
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
