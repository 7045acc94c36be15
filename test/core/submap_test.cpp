#include "sar_slam/core/dpslam/submap.h"
#include "sar_slam/core/dpslam/submap_io.h"
#include "sar_slam/core/grid/map_io.h"
#include "sar_slam/core/mapping/dpslam_pipeline.h"
#include "sar_slam/core/mapping/hierarchical_dpslam_pipeline.h"
#include "sar_slam/core/sim/drive.h"

#include "../support/matchers.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace sar_slam::core {
namespace {

// A scan of one beam: `range` along the laser's x axis (or no return for +inf).
LaserScan OneBeamScan(double stamp, float range) {
  LaserScan scan;
  scan.stamp = stamp;
  scan.angle_min = 0.0f;
  scan.angle_increment = 0.01f;
  scan.range_min = 0.1f;
  scan.range_max = 10.0f;
  scan.ranges = {range};
  return scan;
}

SubmapOptions Limits(double distance, double rotation, int scans) {
  SubmapOptions options;
  options.max_distance = distance;
  options.max_rotation = rotation;
  options.max_scans = scans;
  return options;
}

// A filter's answer at a cut, written by hand: the best trajectory of every scan pushed so far and
// one particle at the last pose.
std::vector<WeightedPose> OneParticle(const Trajectory2D& trajectory) {
  return {{trajectory.back().pose, 1.0}};
}

TEST(SubmapCutter, DistanceLimitTriggersAtTheScanThatReachesIt) {
  SubmapCutter cutter(Limits(2.0, 100.0, 1000));
  Trajectory2D best;
  for (int i = 0; i <= 4; ++i) {  // 0.5 m per scan: 2.0 m exactly at the fifth scan
    const Pose2D odom(0.5 * i, 0.0, 0.0);
    best.emplace_back(i, odom);
    EXPECT_EQ(cutter.Push(OneBeamScan(i, 1.0f), odom, Pose2D()), i == 4) << "scan " << i;
  }
  EXPECT_DOUBLE_EQ(cutter.segment_distance(), 2.0);
  const Submap submap = cutter.Cut(best, OneParticle(best));
  EXPECT_EQ(submap.trajectory.size(), 5u);
  EXPECT_EQ(cutter.segment_scans(), 1u);  // the boundary scan starts the next segment
  EXPECT_EQ(cutter.segment_distance(), 0.0);

  // Just short of the limit does not cut.
  SubmapCutter short_of_it(Limits(2.0 + 1e-9, 100.0, 1000));
  for (int i = 0; i <= 4; ++i) EXPECT_FALSE(short_of_it.Push(OneBeamScan(i, 1.0f), Pose2D(0.5 * i, 0, 0), Pose2D()));
}

TEST(SubmapCutter, RotationLimitSumsHeadingChangesEitherWay) {
  SubmapCutter cutter(Limits(100.0, 1.0, 1000));
  // Turning on the spot +0.25, +0.25, -0.25, +0.25 rad: 1.0 rad turned, 0.5 rad net.
  const double headings[] = {0.0, 0.25, 0.5, 0.25, 0.5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(cutter.Push(OneBeamScan(i, 1.0f), Pose2D(0, 0, headings[i]), Pose2D()), i == 4) << "scan " << i;
  }
  EXPECT_DOUBLE_EQ(cutter.segment_rotation(), 1.0);
  EXPECT_EQ(cutter.segment_distance(), 0.0);
}

TEST(SubmapCutter, ScanCountLimitCountsTheSharedBoundaryScan) {
  SubmapCutter cutter(Limits(100.0, 100.0, 3));
  Trajectory2D best;
  std::vector<bool> cuts;
  for (int i = 0; i < 7; ++i) {
    best.emplace_back(i, Pose2D());
    const bool cut = cutter.Push(OneBeamScan(i, 1.0f), Pose2D(), Pose2D());
    cuts.push_back(cut);
    if (cut) {
      EXPECT_EQ(cutter.Cut(best, OneParticle(best)).trajectory.size(), 3u);
    }
  }
  // Scans 0-2, 2-4, 4-6.
  EXPECT_EQ(cuts, (std::vector<bool>{false, false, true, false, true, false, true}));
}

// A cutter started again (the node's ~reset and load_state) goes on with the ids it is given.
TEST(SubmapCutter, IdsStartAtTheGivenNumber) {
  SubmapCutter cutter(Limits(100.0, 100.0, 2), 7);
  EXPECT_EQ(cutter.next_id(), 7u);
  Trajectory2D best;
  for (int i = 0; i < 3; ++i) {
    best.emplace_back(i, Pose2D(1.0 * i, 0.0, 0.0));
    if (cutter.Push(OneBeamScan(i, 1.0f), Pose2D(1.0 * i, 0, 0), Pose2D())) {
      EXPECT_EQ(cutter.Cut(best, OneParticle(best)).id, 7u + static_cast<unsigned>(i) - 1u);
    }
  }
  EXPECT_EQ(cutter.next_id(), 9u);
}

TEST(SubmapCutter, ConsecutiveSubmapsShareTheBoundaryEvenWhenTheBestLineageSwitches) {
  SubmapCutter cutter(Limits(100.0, 100.0, 3));
  Trajectory2D best;
  for (int i = 0; i < 3; ++i) {
    best.emplace_back(10.0 + i, Pose2D(1.0 * i, 0.0, 0.0));
    cutter.Push(OneBeamScan(10.0 + i, 1.0f), Pose2D(1.0 * i, 0, 0), Pose2D());
  }
  const Submap first = cutter.Cut(best, OneParticle(best));
  EXPECT_EQ(first.id, 0u);
  EXPECT_TRUE(test::IsNearly(first.start.pose, Pose2D(0, 0, 0), 1e-12));
  EXPECT_TRUE(test::IsNearly(first.end.pose, Pose2D(2, 0, 0), 1e-12));
  EXPECT_EQ(first.start.stamp, 10.0);
  EXPECT_EQ(first.end.stamp, 12.0);

  // Two more scans; meanwhile another lineage became best: it puts scan 2 at (2, 1, pi/2) and
  // then drives 1 m forward per scan (along +y in the map).
  for (int i = 3; i < 5; ++i) cutter.Push(OneBeamScan(10.0 + i, 1.0f), Pose2D(1.0 * i, 0, 0), Pose2D());
  Trajectory2D switched = best;
  switched[2].pose = Pose2D(2.0, 1.0, M_PI / 2);
  switched.emplace_back(13.0, Pose2D(2.0, 2.0, M_PI / 2));
  switched.emplace_back(14.0, Pose2D(2.0, 3.0, M_PI / 2));
  const Submap second = cutter.Cut(switched, OneParticle(switched));
  EXPECT_EQ(second.id, 1u);
  // Starts exactly where the first ended; the new lineage's motion is re-anchored there: 1 m
  // forward per scan along the heading the first sub-map ended with (+x).
  EXPECT_EQ(second.start.stamp, first.end.stamp);
  EXPECT_EQ(second.start.pose.x, first.end.pose.x);
  EXPECT_EQ(second.start.pose.y, first.end.pose.y);
  EXPECT_EQ(second.start.pose.theta, first.end.pose.theta);
  ASSERT_EQ(second.trajectory.size(), 3u);
  EXPECT_TRUE(test::IsNearly(second.trajectory[1].pose, Pose2D(3, 0, 0), 1e-12));
  EXPECT_TRUE(test::IsNearly(second.end.pose, Pose2D(4, 0, 0), 1e-12));
  EXPECT_TRUE(test::IsNearly(second.relative(), Pose2D(2, 0, 0), 1e-12));
  EXPECT_EQ(second.end.stamp, 14.0);
}

TEST(SubmapCutter, LocalGridIsInTheStartFrame) {
  GridOptions grid;
  grid.resolution = 0.05;
  SubmapOptions options = Limits(100.0, 100.0, 2);
  options.grid = grid;
  SubmapCutter cutter(options);
  // The robot starts at (10, 5) facing +y, then moves 1 m forward; the laser sits 0.025 m to the
  // left of base_link. Both scans see a wall 2.01 m ahead of the start: in the start frame the hit
  // is at (2.01, 0.025), inside the cell centred at (2.025, 0.025).
  const Pose2D start(10.0, 5.0, M_PI / 2);
  const Pose2D mount(0.0, 0.025, 0.0);
  Trajectory2D best = {{0.0, start}, {1.0, start * Pose2D(1.0, 0.0, 0.0)}};
  cutter.Push(OneBeamScan(0.0, 2.01f), best[0].pose, mount);
  ASSERT_TRUE(cutter.Push(OneBeamScan(1.0, 1.01f), best[1].pose, mount));
  const Submap submap = cutter.Cut(best, OneParticle(best));
  const MapData& map = submap.grid;
  EXPECT_EQ(map.origin.z(), 0.0);
  int occupied = 0;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      if (map.at(col, row) != kMapOccupied) continue;
      ++occupied;
      EXPECT_NEAR(map.origin.x() + (col + 0.5) * map.resolution, 2.025, 1e-9);
      EXPECT_NEAR(map.origin.y() + (row + 0.5) * map.resolution, 0.025, 1e-9);
    }
  }
  EXPECT_EQ(occupied, 1);
  // The cell the first beam leaves from, at the laser, was observed (a miss): the first scan is
  // placed at the start frame's origin.
  const int col0 = static_cast<int>(std::floor((0.01 - map.origin.x()) / map.resolution));
  const int row0 = static_cast<int>(std::floor((0.025 - map.origin.y()) / map.resolution));
  EXPECT_NE(map.at(col0, row0), kMapUnknown);
}

TEST(SubmapCutter, CutRefusesATrajectoryOfTheWrongLength) {
  SubmapCutter cutter(Limits(100.0, 100.0, 2));
  cutter.Push(OneBeamScan(0, 1.0f), Pose2D(), Pose2D());
  cutter.Push(OneBeamScan(1, 1.0f), Pose2D(), Pose2D());
  const Trajectory2D one = {{0.0, Pose2D()}};
  EXPECT_THROW(cutter.Cut(one, OneParticle(one)), std::invalid_argument);
}

TEST(SubmapOptions, ValidatedAndLoadedWithTheirKeys) {
  EXPECT_TRUE(SubmapOptions().Validate().ok());
  EXPECT_EQ(SubmapOptions().grid.max_usable_range, 15.0);
  EXPECT_THROW(SubmapCutter(Limits(0.0, 1.0, 10)), std::invalid_argument);
  EXPECT_THROW(SubmapCutter(Limits(1.0, -1.0, 10)), std::invalid_argument);
  EXPECT_THROW(SubmapCutter(Limits(1.0, 1.0, 1)), std::invalid_argument);
  ParamMap params;
  params.Set("submap/max_distance", 3.0);
  params.Set("submap/max_scans", std::int64_t{50});
  params.Set("submap/grid/resolution", 0.1);
  Result<SubmapOptions> loaded = LoadOptions<SubmapOptions>(params, "submap");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  EXPECT_EQ(loaded.value().max_distance, 3.0);
  EXPECT_EQ(loaded.value().max_scans, 50);
  EXPECT_EQ(loaded.value().grid.resolution, 0.1);
  EXPECT_EQ(loaded.value().max_rotation, SubmapOptions().max_rotation);

  ParamMap bad;
  bad.Set("submap/max_distanse", 3.0);
  bad.Set("submap/max_scans", std::int64_t{1});
  bad.Set("submap/grid/resolution", -0.1);
  Result<SubmapOptions> refused = LoadOptions<SubmapOptions>(bad, "submap");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().problems().size(), 3u) << refused.error();
  EXPECT_NE(refused.error().find("'submap/max_distanse' (did you mean 'submap/max_distance'?)"), std::string::npos)
      << refused.error();
}

TEST(CloudCovariance, KnownSpreadInARotatedFrame) {
  // Two particles 0.1 m either side of the frame's origin along the frame's own x axis.
  const Pose2D frame(3.0, -1.0, M_PI / 2);
  const std::vector<WeightedPose> cloud = {{frame * Pose2D(0.1, 0.0, 0.0), 0.5}, {frame * Pose2D(-0.1, 0.0, 0.0), 0.5}};
  const Eigen::Matrix3d c = CloudCovarianceInFrame(cloud, frame);
  EXPECT_NEAR(c(0, 0), 0.01, 1e-12);
  const double y_theta_block = c.bottomRightCorner<2, 2>().norm();
  EXPECT_NEAR(y_theta_block, 0.0, 1e-12);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(c(0, 2), 0.0, 1e-12);
}

TEST(CloudCovariance, HeadingsAcrossPiDoNotWrap) {
  const std::vector<WeightedPose> cloud = {{Pose2D(0, 0, M_PI - 0.01), 1.0}, {Pose2D(0, 0, -M_PI + 0.01), 1.0}};
  const Eigen::Matrix3d c = CloudCovarianceInFrame(cloud, Pose2D());
  EXPECT_NEAR(c(2, 2), 1e-4, 1e-12);  // deviations of +-0.01 rad, not +-pi
}

TEST(CloudCovariance, SymmetricPositiveSemiDefiniteForARandomCloud) {
  std::mt19937 prng(42);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<WeightedPose> cloud;
    for (int i = 0; i < 30; ++i) cloud.push_back({Pose2D(5 + noise(prng), -2 + noise(prng), 3.0 + noise(prng)), weight(prng)});
    const Eigen::Matrix3d c = CloudCovarianceInFrame(cloud, Pose2D(noise(prng), noise(prng), noise(prng)));
    EXPECT_EQ(c, c.transpose());
    const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues();
    EXPECT_GE(eigenvalues.minCoeff(), -1e-12) << "trial " << trial;
  }
  EXPECT_EQ(CloudCovarianceInFrame({{Pose2D(1, 2, 3), 1.0}}, Pose2D()), Eigen::Matrix3d::Zero());
  EXPECT_THROW(CloudCovarianceInFrame({{Pose2D(), 0.0}, {Pose2D(1, 0, 0), 0.0}}, Pose2D()), std::invalid_argument);
}

// The real filter behind the pipeline: sub-maps cover every scan once (boundaries shared), each
// within its limits, and each starts where the previous one ended.
template <typename Pipeline>
void ExpectChainCoversEveryScanWithinItsLimits(Pipeline& pipeline) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.laser = LaserProfile::SickLms200(181);
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  std::size_t scans = 0;
  for (std::size_t i = 0; i < frames.size() && scans < 60; i += 4, ++scans) {
    pipeline.AddScan({frames[i].scan, frames[i].odom, drive.laser_mount});
  }
  pipeline.FinishSubmaps();
  const std::vector<Submap>& submaps = pipeline.submaps();
  ASSERT_GE(submaps.size(), 8u);
  std::size_t covered = 1;
  for (std::size_t k = 0; k < submaps.size(); ++k) {
    SCOPED_TRACE("sub-map " + std::to_string(k));
    EXPECT_EQ(submaps[k].id, k);
    EXPECT_LE(submaps[k].trajectory.size(), 8u);
    EXPECT_GE(submaps[k].trajectory.size(), 2u);
    covered += submaps[k].trajectory.size() - 1;
    EXPECT_EQ(submaps[k].relative_covariance, submaps[k].relative_covariance.transpose());
    EXPECT_GT(submaps[k].grid.width, 0);
    if (k > 0) {
      EXPECT_EQ(submaps[k].start.stamp, submaps[k - 1].end.stamp);
      EXPECT_TRUE(test::IsNearly(submaps[k].start.pose, submaps[k - 1].end.pose, 0.0));
    }
  }
  EXPECT_EQ(covered, scans);
}

TEST(DpSlamPipelineSubmaps, ChainCoversEveryScanWithinItsLimits) {
  DpSlamOptions options;
  options.particles = 4;
  DpSlamPipeline pipeline(options, 5, Limits(1.5, M_PI / 2, 8));
  ExpectChainCoversEveryScanWithinItsLimits(pipeline);
}

// The hierarchical variant cuts its best high-level particle's trajectory the same way.
TEST(DpSlamPipelineSubmaps, HierarchicalChainCoversEveryScanWithinItsLimits) {
  HierarchicalDpSlamOptions hierarchy;
  hierarchy.segment_scans = 10;
  hierarchy.low_particles = 4;
  hierarchy.high_particles = 5;
  HierarchicalDpSlamPipeline pipeline(DpSlamOptions(), hierarchy, 5, Limits(1.5, M_PI / 2, 8));
  ExpectChainCoversEveryScanWithinItsLimits(pipeline);
}

TEST(SubmapIo, WritesAndReadsBackExactly) {
  SubmapCutter cutter(Limits(100.0, 100.0, 2));
  const Trajectory2D best = {{1.25, Pose2D(0.1, 0.2, 0.3)}, {2.5, Pose2D(1.0 / 3.0, -2.0 / 7.0, 1.0)}};
  cutter.Push(OneBeamScan(1.25, 2.01f), best[0].pose, Pose2D());
  cutter.Push(OneBeamScan(2.5, 2.01f), best[1].pose, Pose2D());
  const Submap submap =
      cutter.Cut(best, {{Pose2D(0.3, 0.1, 0.9), 0.25}, {Pose2D(0.4, -0.1, 1.1), 0.75}});
  const std::string folder = ::testing::TempDir() + "/submap_io_test";
  std::filesystem::remove_all(folder);
  WriteSubmaps(folder, {submap, submap});
  const std::vector<SubmapRecord> records = ReadSubmapsJson(folder + "/submaps.json");
  ASSERT_EQ(records.size(), 2u);
  const SubmapRecord& r = records[0];
  EXPECT_EQ(r.id, submap.id);
  EXPECT_EQ(r.scans, 2u);
  EXPECT_EQ(r.start.stamp, 1.25);
  EXPECT_EQ(r.end.stamp, 2.5);
  EXPECT_EQ(r.end.pose.x, submap.end.pose.x);
  EXPECT_EQ(r.end.pose.y, submap.end.pose.y);
  EXPECT_EQ(r.end.pose.theta, submap.end.pose.theta);
  EXPECT_EQ(r.relative.x, submap.relative().x);
  EXPECT_EQ(r.covariance, submap.relative_covariance);
  EXPECT_NE(r.covariance, Eigen::Matrix3d::Zero());
  EXPECT_EQ(r.grid_yaml, "submaps/000.yaml");
  const MapData grid = LoadMap(folder + "/" + r.grid_yaml);
  EXPECT_EQ(grid.width, submap.grid.width);
  EXPECT_EQ(grid.origin, submap.grid.origin);
}

TEST(SubmapIo, MalformedFileNamesTheField) {
  const std::string path = ::testing::TempDir() + "/submaps_bad.json";
  std::ofstream(path) << "{\"submaps\": [{\"id\": 0, \"scans\": 2, \"start\": {\"stamp\": 1, \"x\": 0, \"y\": 0}}]}";
  try {
    ReadSubmapsJson(path);
    FAIL() << "a record without start.theta was accepted";
  } catch (const SubmapIoError& e) {
    EXPECT_NE(std::string(e.what()).find("submaps[0].start: missing number 'theta'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadSubmapsJson(path + ".missing"), SubmapIoError);
}

}  // namespace
}  // namespace sar_slam::core
