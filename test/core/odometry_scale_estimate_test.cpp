#include "sar_slam/core/dpslam/odometry_scale_estimate.h"
#include "sar_slam/core/dpslam/local_scan_matcher.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace sar_slam::core {
namespace {

// Drives `steps` steps of `step` whose odometry is 1 / truth_scale times the true step, predicting
// each with the estimate as the filter does: the scan's own top lies at the prediction's error,
// (truth_scale - used) times the step's translation seen from the predicted pose, plus seeded
// Gaussian noise of `noise` m per axis.
void Drive(OdometryScaleEstimate& estimate, double truth_scale, int steps, const Pose2D& step,
           const Eigen::Matrix3d& scan, double noise = 0.0, std::uint32_t seed = 1) {
  std::mt19937 prng(seed);
  std::normal_distribution<double> unit;
  const double c = std::cos(step.theta), s = std::sin(step.theta);
  for (int i = 0; i < steps; ++i) {
    const double used = estimate.scale();
    const double error = truth_scale - used;
    const Pose2D offset(error * (c * step.x + s * step.y) + noise * unit(prng),
                        error * (-s * step.x + c * step.y) + noise * unit(prng), 0.0);
    estimate.Add(step, used, offset, scan);
  }
}

// The estimate without its prior: the steps' weighted least squares alone.
OdometryScaleOptions NoPrior() {
  OdometryScaleOptions options;
  options.prior_weight = 0.0;
  return options;
}


// A view that fixes the pose well across the robot and weakly along it (a corridor with a door).
TEST(OdometryScaleEstimate, FindsTheScaleWhereTheScanSeesLittleAlongTheSteps) {
  const Eigen::Matrix3d corridor = Eigen::Vector3d(5.0, 300.0, 200.0).asDiagonal();
  OdometryScaleEstimate estimate(NoPrior());
  EXPECT_EQ(estimate.scale(), 1.0);
  Drive(estimate, 0.97, 2000, Pose2D(0.05, 0.0, 0.0), corridor);  // 100 m
  EXPECT_NEAR(estimate.scale(), 0.97, 0.002);
  EXPECT_EQ(estimate.steps(), 2000u);
}

// The same when each step also turns: the step's translation is seen from the turned pose.
TEST(OdometryScaleEstimate, FindsTheScaleOnTurningSteps) {
  const Eigen::Matrix3d view = Eigen::Vector3d(40.0, 60.0, 200.0).asDiagonal();
  OdometryScaleEstimate estimate(NoPrior());
  Drive(estimate, 1.04, 2000, Pose2D(0.04, 0.01, 0.3), view);
  EXPECT_NEAR(estimate.scale(), 1.04, 0.002);
}

// Where the scan sees nothing along the step (a blank corridor) its top says nothing about the
// step's length, and the estimate stays at its prior however far along the corridor the top lies.
TEST(OdometryScaleEstimate, AStepTheScanCannotSeeAlongCountsForNothing) {
  const Eigen::Matrix3d blank = Eigen::Vector3d(0.0, 300.0, 200.0).asDiagonal();
  OdometryScaleEstimate estimate(OdometryScaleOptions{});
  for (int i = 0; i < 100; ++i) estimate.Add(Pose2D(0.05, 0.0, 0.0), 1.0, Pose2D(0.01, 0.0, 0.0), blank);
  EXPECT_EQ(estimate.scale(), 1.0);
  EXPECT_EQ(estimate.weight(), 0.0);
  EXPECT_EQ(estimate.steps(), 0u);
  estimate.Add(Pose2D(), 1.0, Pose2D(0.01, 0.0, 0.0), Eigen::Matrix3d::Identity() * 100.0);  // standing still
  EXPECT_EQ(estimate.steps(), 0u);
}

// The odometry changes (the robot leaves a smooth floor for rubble): after five half-lives the
// estimate has left the old scale for the new one. Noisy corrections (2 mm per axis and step,
// more than the 1.5 mm of a 3 % error on a 5 cm step) average out.
TEST(OdometryScaleEstimate, FollowsAChangeOfTheOdometryAndAveragesNoiseOut) {
  const Eigen::Matrix3d view = Eigen::Vector3d(100.0, 100.0, 200.0).asDiagonal();
  const OdometryScaleOptions options = NoPrior();
  OdometryScaleEstimate estimate(options);
  Drive(estimate, 0.97, 2000, Pose2D(0.05, 0.0, 0.0), view, 0.002, 3);
  EXPECT_NEAR(estimate.scale(), 0.97, 0.005);
  const int five_half_lives = static_cast<int>(5.0 * options.half_life / 0.05);
  Drive(estimate, 1.05, five_half_lives, Pose2D(0.05, 0.0, 0.0), view, 0.002, 4);
  EXPECT_NEAR(estimate.scale(), 1.05, 0.005);
}

// The prior counts as prior_weight of the steps' weight w = v' H v: a view that sees little along
// the steps (the corridor above: w = 0.0125 a step, 7 in all after the fading) leaves the estimate
// near 1, a view that sees well (100 for H's x: w = 0.25 a step, 144 in all) moves it most of
// the way; in between, the estimate is the weighted mean of the prior's 1 and the steps' scale.
TEST(OdometryScaleEstimate, ThePriorHoldsTheScaleUntilTheScansHaveSaidEnough) {
  for (const double along : {5.0, 100.0}) {
    const Eigen::Matrix3d view = Eigen::Vector3d(along, 300.0, 200.0).asDiagonal();
    const OdometryScaleOptions options;
    OdometryScaleEstimate with_prior(options), without(NoPrior());
    Drive(with_prior, 0.97, 2000, Pose2D(0.05, 0.0, 0.0), view);
    Drive(without, 0.97, 2000, Pose2D(0.05, 0.0, 0.0), view);
    const double share = with_prior.weight() / (with_prior.weight() + options.prior_weight);
    EXPECT_NEAR(without.scale(), 0.97, 0.002) << along;
    EXPECT_NEAR(with_prior.scale(), 1.0 - share * 0.03, 0.003) << along;
  }
}

// With half_life 0 the steps never fade: the weight is the plain sum of the steps' weights, and a
// change of the odometry late in a run moves the estimate only by its share of the distance.
TEST(OdometryScaleEstimate, WithoutAHalfLifeEveryStepCountsForTheWholeRun) {
  const Eigen::Matrix3d view = Eigen::Vector3d(100.0, 100.0, 200.0).asDiagonal();
  OdometryScaleOptions options = NoPrior();
  options.half_life = 0.0;
  OdometryScaleEstimate estimate(options);
  Drive(estimate, 0.97, 3000, Pose2D(0.05, 0.0, 0.0), view);
  EXPECT_NEAR(estimate.weight(), 3000 * 0.05 * 0.05 * 100.0, 1e-6);
  EXPECT_NEAR(estimate.scale(), 0.97, 1e-9);
  Drive(estimate, 1.03, 1000, Pose2D(0.05, 0.0, 0.0), view);  // a quarter of the distance
  EXPECT_NEAR(estimate.scale(), 0.985, 0.002);
}

TEST(OdometryScaleEstimate, IsHeldWithinItsBounds) {
  const Eigen::Matrix3d view = Eigen::Vector3d(100.0, 100.0, 200.0).asDiagonal();
  OdometryScaleEstimate low(OdometryScaleOptions{}), high(OdometryScaleOptions{});
  Drive(low, 0.5, 2000, Pose2D(0.05, 0.0, 0.0), view);
  Drive(high, 2.0, 2000, Pose2D(0.05, 0.0, 0.0), view);
  EXPECT_EQ(low.scale(), OdometryScaleOptions{}.min_scale);
  EXPECT_EQ(high.scale(), OdometryScaleOptions{}.max_scale);
}

TEST(OdometryScaleEstimate, SavedAndLoadedGoesOnAlike) {
  const Eigen::Matrix3d view = Eigen::Vector3d(30.0, 100.0, 200.0).asDiagonal();
  OdometryScaleEstimate a(OdometryScaleOptions{});
  Drive(a, 0.98, 300, Pose2D(0.05, 0.0, 0.0), view, 0.001, 5);
  std::stringstream file;
  BinaryWriter out(file);
  a.Save(out);
  OdometryScaleEstimate b(OdometryScaleOptions{});
  BinaryReader in(file);
  ASSERT_TRUE(b.Load(in).ok());
  EXPECT_EQ(b.scale(), a.scale());
  Drive(a, 0.98, 100, Pose2D(0.05, 0.0, 0.0), view, 0.001, 6);
  Drive(b, 0.98, 100, Pose2D(0.05, 0.0, 0.0), view, 0.001, 6);
  EXPECT_EQ(b.scale(), a.scale());

  std::stringstream truncated(file.str().substr(0, 10));
  BinaryReader short_in(truncated);
  const double before = b.scale();
  EXPECT_FALSE(b.Load(short_in).ok());
  EXPECT_EQ(b.scale(), before);
}

TEST(OdometryScaleEstimate, RejectsBadOptions) {
  OdometryScaleOptions options;
  options.half_life = -1.0;
  EXPECT_THROW(OdometryScaleEstimate{options}, std::invalid_argument);
  options = OdometryScaleOptions{};
  options.min_scale = 1.1;
  EXPECT_THROW(OdometryScaleEstimate{options}, std::invalid_argument);
  options = OdometryScaleOptions{};
  options.prior_weight = -1.0;
  EXPECT_THROW(OdometryScaleEstimate{options}, std::invalid_argument);
}

// The local matcher and the estimate together, as the filter chains them, on a SICK drive through
// the demo office whose odometry is 3 % long: the estimate finds the scale from the scan's tops and
// information alone (without its prior, which this drive's few metres would not outweigh).
TEST(OdometryScaleEstimate, FindsALongOdometryWithTheLocalMatcher) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.laser = LaserProfile::SickLms200(181);
  const std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  LocalScanMatcher matcher(LocalScanMatcherOptions{});
  OdometryScaleEstimate estimate(NoPrior());
  constexpr double kOdometryScale = 1.03;  // the wheels say 3 % more than the robot drove
  Pose2D chain = frames[0].truth;
  matcher.Update(frames[0].scan, drive.laser_mount, chain);
  const std::size_t count = frames.size();
  for (std::size_t i = 2; i < count; i += 2) {
    const Pose2D truth_step = Between(frames[i - 2].truth, frames[i].truth);
    const Pose2D odometry_step(kOdometryScale * truth_step.x, kOdometryScale * truth_step.y, truth_step.theta);
    const double used = estimate.scale();
    const Pose2D predicted = chain * Pose2D(used * odometry_step.x, used * odometry_step.y, odometry_step.theta);
    const LocalMatchResult r = matcher.Update(frames[i].scan, drive.laser_mount, predicted, true);
    chain = r.pose;
    if (r.accepted) estimate.Add(odometry_step, used, Between(predicted, r.scan_top), r.information);
  }
  EXPECT_NEAR(estimate.scale(), 1.0 / kOdometryScale, 0.005) << "after " << estimate.steps() << " matched steps";
}

}  // namespace
}  // namespace sar_slam::core
