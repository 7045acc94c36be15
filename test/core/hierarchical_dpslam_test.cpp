#include "sar_slam/core/dpslam/hierarchical_dpslam.h"
#include "sar_slam/core/eval/trajectory_error.h"
#include "sar_slam/core/mapping/dpslam_pipeline.h"
#include "sar_slam/core/mapping/hierarchical_dpslam_pipeline.h"
#include "sar_slam/core/mapping/pipeline_factory.h"
#include "sar_slam/core/sim/drive.h"

#include "../support/matchers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace sar_slam::core {
namespace {

using test::IsNearly;

// Poses at path lengths 0, 1, 3, 4 of 4 m: the drift applies 0, 1/4, 3/4 and all of itself, the
// heading part rotating each position about the start.
TEST(SpreadDrift, SpreadsTheDriftLinearlyInPathLength) {
  const std::vector<Pose2D> segment = {{0, 0, 0}, {1, 0, 0.1}, {1, 2, 0.2}, {2, 2, -0.1}};
  const std::vector<Pose2D> out = SpreadDrift(segment, Pose2D(0.4, -0.8, 0.2));
  ASSERT_EQ(out.size(), 4u);
  EXPECT_TRUE(IsNearly(out[0], Pose2D(0, 0, 0), 1e-12));
  const double a1 = 0.05, a2 = 0.15, a3 = 0.2;  // f_i * 0.2
  EXPECT_TRUE(IsNearly(out[1], Pose2D(std::cos(a1) + 0.1, std::sin(a1) - 0.2, 0.15), 1e-12));
  EXPECT_TRUE(IsNearly(out[2], Pose2D(std::cos(a2) - 2 * std::sin(a2) + 0.3, std::sin(a2) + 2 * std::cos(a2) - 0.6, 0.35), 1e-12));
  EXPECT_TRUE(IsNearly(out[3], Pose2D(2 * std::cos(a3) - 2 * std::sin(a3) + 0.4, 2 * std::sin(a3) + 2 * std::cos(a3) - 0.8, 0.1), 1e-12));
  // Without a heading part it is a linear shift of the positions.
  const std::vector<Pose2D> shifted = SpreadDrift(segment, Pose2D(0.4, -0.8, 0.0));
  EXPECT_TRUE(IsNearly(shifted[1], Pose2D(1.1, -0.2, 0.1), 1e-12));
  EXPECT_TRUE(IsNearly(shifted[2], Pose2D(1.3, 1.4, 0.2), 1e-12));
  EXPECT_TRUE(IsNearly(shifted[3], Pose2D(2.4, 1.2, -0.1), 1e-12));
}

TEST(SpreadDrift, UsesRotationThenIndexWhenTheSegmentDoesNotTranslate) {
  // Turning on the spot by 0.3 then 0.1 rad: fractions 0, 3/4, 1 (the rotation about the start
  // leaves the positions where they are).
  const std::vector<Pose2D> turning = {{1, 1, 0}, {1, 1, 0.3}, {1, 1, 0.4}};
  const std::vector<Pose2D> turned = SpreadDrift(turning, Pose2D(0.4, 0, 0.8));
  EXPECT_TRUE(IsNearly(turned[1], Pose2D(1.3, 1, 0.9), 1e-12));
  EXPECT_TRUE(IsNearly(turned[2], Pose2D(1.4, 1, 1.2), 1e-12));
  // Standing still: fractions 0, 1/2, 1 by index; the heading wraps into (-pi, pi].
  const std::vector<Pose2D> still = {{0, 0, 3.0}, {0, 0, 3.0}, {0, 0, 3.0}};
  const std::vector<Pose2D> moved = SpreadDrift(still, Pose2D(0, 1, 0.5));
  EXPECT_TRUE(IsNearly(moved[1], Pose2D(0, 0.5, 3.25), 1e-12));
  EXPECT_TRUE(IsNearly(moved[2], Pose2D(0, 1, 3.5 - 2 * M_PI), 1e-12));
  EXPECT_TRUE(SpreadDrift({}, Pose2D(1, 1, 1)).empty());
}

// The drive of dpslam_filter_test.cpp: the demo office with strongly drifting odometry (3 % scale,
// 2 deg/m heading bias) and a SICK LMS200, the first two corridors (~25 m) at 2.5 Hz.
struct DemoDrive {
  DriveOptions drive;
  std::vector<DriveFrame> frames;  // the scans used
};

DemoDrive DriftingDemoDrive() {
  DemoDrive out;
  const DemoScenario demo = OfficeLoopDemo();
  out.drive.drift.scale_error = 0.03;
  out.drive.drift.heading_bias_per_metre = 0.035;
  out.drive.seed = 3;
  out.drive.laser = LaserProfile::SickLms200(181);
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, out.drive);
  frames.resize(std::min<std::size_t>(frames.size(), 400));
  for (std::size_t i = 0; i < frames.size(); i += 4) out.frames.push_back(frames[i]);
  return out;
}

HierarchicalDpSlamOptions SmallHierarchy() {
  HierarchicalDpSlamOptions options;
  options.segment_scans = 10;
  options.segment_distance = 0.0;
  options.low_particles = 4;
  options.high_particles = 10;
  return options;
}

// Measured (seed 42): odometry 0.450 m, hierarchical 0.028 m in 9 segments (0.026 m with each
// segment's estimates started afresh, 0.040 m with the blind drift samples and weights of before
// 2026-12-24; the flat filter with 8 particles: 0.017 m). The
// bounds leave a factor 2 over the blind figure.
TEST(HierarchicalDpSlam, CorrectsDriftingOdometryInTheDemoWorld) {
  const DemoDrive demo = DriftingDemoDrive();
  HierarchicalDpSlam filter(DpSlamOptions(), SmallHierarchy(), 42);
  Trajectory2D truth, odometry;
  for (const DriveFrame& f : demo.frames) {
    filter.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    truth.emplace_back(f.stamp, f.truth);
    odometry.emplace_back(f.stamp, f.odom);
  }
  const Trajectory2D estimate = filter.BestTrajectory();
  ASSERT_EQ(estimate.size(), truth.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) EXPECT_EQ(estimate[i].stamp, truth[i].stamp) << i;
  EXPECT_EQ(filter.segments(), (demo.frames.size() - 1) / 10);
  const double odometry_ate = EvaluateTrajectory(truth, odometry).ate_rmse;
  const double slam_ate = EvaluateTrajectory(truth, estimate).ate_rmse;
  EXPECT_GT(odometry_ate, 0.3);
  EXPECT_LT(slam_ate, 0.08) << "odometry " << odometry_ate << " m, hierarchical " << slam_ate << " m";
  EXPECT_LT(slam_ate, odometry_ate / 5.0);
  EXPECT_LE(filter.grid().node_count(), 2u * filter.particle_count() - 1);
  EXPECT_EQ(filter.grid().CheckInvariants(), "");
  std::cout << "ATE odometry " << odometry_ate << " m, hierarchical DP-SLAM " << slam_ate << " m, "
            << filter.segments() << " segments, " << filter.resamplings() << " high-level resamplings\n";
}

// The ATE of the hierarchy on the drifting demo drive with the given options.
double DemoAte(const DpSlamOptions& low, const HierarchicalDpSlamOptions& options, std::uint64_t seed) {
  const DemoDrive demo = DriftingDemoDrive();
  HierarchicalDpSlam filter(low, options, seed);
  Trajectory2D truth;
  for (const DriveFrame& f : demo.frames) {
    filter.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    truth.emplace_back(f.stamp, f.truth);
  }
  return EvaluateTrajectory(truth, filter.BestTrajectory()).ate_rmse;
}

// With the low level's matching off, each segment hands up its odometry: 3 % too long and turning
// 2 deg a metre, about 7 cm and 0.7 deg a segment here. The drift prior is set for that (2 cm and
// 0.3 deg per metre, twice the defaults, which expect a low level that matches). Blind drift
// samples of 10 particles rarely land within a cell of the walls; the drift climb moves each
// sample to the top of the segment's posterior in its map. Measured (seeds 1-3): blind 0.308 /
// 0.253 / 0.290 m, climbed 0.059 / 0.058 / 0.076 m; the bound is twice the worst.
TEST(HierarchicalDpSlam, TheDriftClimbCorrectsWhatTheLowLevelLeaves) {
  DpSlamOptions low;
  low.matcher.enabled = false;
  low.local_matcher.enabled = false;
  HierarchicalDpSlamOptions blind = SmallHierarchy();
  blind.drift.trans_per_metre = 0.02;
  blind.drift.trans_per_rad = 0.01;
  blind.drift.rot_per_metre = 0.005;
  blind.drift.rot_per_rad = 0.01;
  HierarchicalDpSlamOptions climbed = blind;
  blind.match_drift = false;
  for (std::uint64_t seed : {1, 2, 3}) {
    const double blind_ate = DemoAte(low, blind, seed), climbed_ate = DemoAte(low, climbed, seed);
    EXPECT_LT(climbed_ate, 0.15) << "seed " << seed;
    EXPECT_LT(climbed_ate, blind_ate / 3.0) << "seed " << seed << ": blind " << blind_ate << " m";
    std::cout << "seed " << seed << ": ATE with blind drift samples " << blind_ate << " m, climbed " << climbed_ate
              << " m\n";
  }
}

// The drift climbs run in parallel, the draws made before: the thread count changes nothing.
TEST(HierarchicalDpSlam, ThreadCountChangesNothing) {
  const DemoDrive demo = DriftingDemoDrive();
  DpSlamOptions one, two;
  one.threads = 1;
  two.threads = 2;
  HierarchicalDpSlamOptions options = SmallHierarchy();
  options.segment_scans = 6;
  HierarchicalDpSlam a(one, options, 5), b(two, options, 5);
  for (std::size_t i = 0; i < 60; ++i) {
    const DriveFrame& f = demo.frames[i];
    a.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    b.AddScan(f.scan, f.odom, demo.drive.laser_mount);
  }
  const Trajectory2D ta = a.BestTrajectory(), tb = b.BestTrajectory();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].pose.x, tb[i].pose.x) << i;
    EXPECT_EQ(ta[i].pose.y, tb[i].pose.y) << i;
    EXPECT_EQ(ta[i].pose.theta, tb[i].pose.theta) << i;
  }
  EXPECT_EQ(a.BestMap().cells, b.BestMap().cells);
  EXPECT_GT(a.segments(), 5u);
}

TEST(HierarchicalDpSlam, SameSeedSameTrajectoryOtherSeedOtherTrajectory) {
  const DemoDrive demo = DriftingDemoDrive();
  HierarchicalDpSlamOptions options = SmallHierarchy();
  options.segment_scans = 6;
  options.high_particles = 5;
  HierarchicalDpSlam a(DpSlamOptions(), options, 9), b(DpSlamOptions(), options, 9), c(DpSlamOptions(), options, 10);
  for (std::size_t i = 0; i < 40; ++i) {
    const DriveFrame& f = demo.frames[i];
    a.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    b.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    c.AddScan(f.scan, f.odom, demo.drive.laser_mount);
  }
  const Trajectory2D ta = a.BestTrajectory(), tb = b.BestTrajectory(), tc = c.BestTrajectory();
  ASSERT_EQ(ta.size(), 40u);
  ASSERT_EQ(tb.size(), 40u);
  ASSERT_EQ(tc.size(), 40u);
  bool differs = false;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].pose.x, tb[i].pose.x);
    EXPECT_EQ(ta[i].pose.y, tb[i].pose.y);
    EXPECT_EQ(ta[i].pose.theta, tb[i].pose.theta);
    differs = differs || ta[i].pose.x != tc[i].pose.x;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.BestMap().cells, b.BestMap().cells);
}

// Segments end at segment_scans or segment_distance, and consecutive segments share their boundary
// scan: 25 scans in segments of 6 new scans close 4 segments (the 25th ends the fourth and starts
// the fifth), and the trajectory still has one pose per scan.
TEST(HierarchicalDpSlam, ClosesSegmentsByScansOrDistanceAndKeepsEveryScan) {
  const DemoDrive demo = DriftingDemoDrive();
  HierarchicalDpSlamOptions options = SmallHierarchy();
  options.segment_scans = 6;
  options.high_particles = 3;
  HierarchicalDpSlam by_scans(DpSlamOptions(), options, 1);
  options.segment_scans = 1000;
  options.segment_distance = 1.0;
  HierarchicalDpSlam by_distance(DpSlamOptions(), options, 1);
  EXPECT_EQ(by_scans.BestTrajectory().size(), 0u);
  EXPECT_TRUE(by_scans.Particles().empty());
  double path = 0.0;
  std::size_t expected_by_distance = 0;
  for (std::size_t i = 0; i < 25; ++i) {
    const DriveFrame& f = demo.frames[i];
    if (i > 0) path += (f.odom.translation() - demo.frames[i - 1].odom.translation()).norm();
    if (path >= 1.0) {
      ++expected_by_distance;
      path = 0.0;
    }
    by_scans.AddScan(f.scan, f.odom, demo.drive.laser_mount);
    by_distance.AddScan(f.scan, f.odom, demo.drive.laser_mount);
  }
  EXPECT_EQ(by_scans.segments(), 4u);
  EXPECT_EQ(by_scans.scans_processed(), 25u);
  EXPECT_EQ(by_scans.BestTrajectory().size(), 25u);
  EXPECT_GT(expected_by_distance, 2u);
  EXPECT_EQ(by_distance.segments(), expected_by_distance);
  EXPECT_EQ(by_distance.BestTrajectory().size(), 25u);
  // The first pose is the first odometry pose: the map frame starts there.
  EXPECT_TRUE(IsNearly(by_scans.BestTrajectory().front().pose, demo.frames[0].odom, 0.0));
  EXPECT_TRUE(IsNearly(by_scans.BestPose(), by_scans.BestTrajectory().back().pose, 1e-12));
  const std::vector<WeightedPose> particles = by_scans.Particles();
  ASSERT_EQ(particles.size(), 3u);
  double total = 0.0;
  for (const WeightedPose& p : particles) total += p.weight;
  EXPECT_NEAR(total, 1.0, 1e-12);
  // The map holds the open segment's scans too: it has walls and free space.
  const MapData map = by_scans.BestMap();
  ASSERT_GT(map.width, 0);
  std::size_t occupied = 0, free = 0;
  for (const std::int8_t c : map.cells) {
    occupied += c == kMapOccupied;
    free += c == kMapFree;
  }
  EXPECT_GT(occupied, 100u);
  EXPECT_GT(free, 1000u);
}

TEST(HierarchicalDpSlam, RejectsBadOptions) {
  HierarchicalDpSlamOptions options;
  options.high_particles = 0;
  EXPECT_THROW(HierarchicalDpSlam(DpSlamOptions(), options, 1), std::invalid_argument);
  DpSlamOptions low;
  low.particles = 0;
  EXPECT_THROW(HierarchicalDpSlam(low, HierarchicalDpSlamOptions(), 1), std::invalid_argument);

  ParamMap params;
  params.Set("hierarchical/segment_distance", -1.0);
  params.Set("hierarchical/drift/rot_per_rad", 2.0);
  params.Set("hierarchical/high_particle", std::int64_t{5});
  const Result<HierarchicalDpSlamOptions> loaded = LoadOptions<HierarchicalDpSlamOptions>(params, "hierarchical");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().problems().size(), 3u) << loaded.error();
  EXPECT_NE(loaded.error().find("hierarchical/segment_distance"), std::string::npos) << loaded.error();
  EXPECT_NE(loaded.error().find("hierarchical/drift/rot_per_rad"), std::string::npos) << loaded.error();
  EXPECT_NE(loaded.error().find("did you mean 'hierarchical/high_particles'"), std::string::npos) << loaded.error();
}

// --pipeline dpslam runs the flat filter unless hierarchical/enabled is true.
TEST(HierarchicalDpSlam, PipelineFactorySwitchesOnTheEnabledParameter) {
  ParamMap params;
  const auto flat = CreatePipeline("dpslam", params, 1);
  ASSERT_TRUE(flat.ok()) << flat.error();
  EXPECT_NE(dynamic_cast<const DpSlamPipeline*>(flat.value().get()), nullptr);
  params.Set("hierarchical/enabled", true);
  params.Set("hierarchical/high_particles", std::int64_t{7});
  const auto hierarchical = CreatePipeline("dpslam", params, 1);
  ASSERT_TRUE(hierarchical.ok()) << hierarchical.error();
  const auto* pipeline = dynamic_cast<const HierarchicalDpSlamPipeline*>(hierarchical.value().get());
  ASSERT_NE(pipeline, nullptr);
  EXPECT_EQ(pipeline->name(), "dpslam");
  const DemoDrive demo = DriftingDemoDrive();
  ScanInput input{demo.frames[0].scan, demo.frames[0].odom, demo.drive.laser_mount};
  ASSERT_TRUE(hierarchical.value()->AddScan(input));
  EXPECT_EQ(pipeline->filter().particle_count(), 7u);
  EXPECT_EQ(hierarchical.value()->trajectory().size(), 1u);
  // The section is checked even when the flat filter runs.
  ParamMap bad;
  bad.Set("hierarchical/segment_scans", std::int64_t{0});
  EXPECT_FALSE(CreatePipeline("dpslam", bad, 1).ok());
  EXPECT_FALSE(CreatePipeline("odometry", bad, 1).ok());
  EXPECT_NE(DescribePipelineOptions("dpslam").find("hierarchical/drift/trans_per_metre"), std::string::npos);
}

}  // namespace
}  // namespace sar_slam::core
