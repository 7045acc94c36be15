#include "sar_slam/core/eval/dpslam_scaling.h"

#include "sar_slam/core/dpslam/map_copy_grid.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace sar_slam::core {
namespace {

TEST(DpSlamScaling, NearestRankQuantile) {
  EXPECT_EQ(NearestRankQuantile({5, 1, 4, 2, 3}, 0.5), 3.0);
  EXPECT_EQ(NearestRankQuantile({5, 1, 4, 2, 3}, 0.9), 5.0);
  EXPECT_EQ(NearestRankQuantile({5, 1, 4, 2, 3}, 0.0), 1.0);
  EXPECT_EQ(NearestRankQuantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.0);
  EXPECT_EQ(NearestRankQuantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.5), 5.0);
  EXPECT_EQ(NearestRankQuantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.91), 10.0);
  EXPECT_EQ(NearestRankQuantile({}, 0.5), 0.0);
}

TEST(DpSlamScaling, MedianUpdateMsSplitsResamplingUpdatesFromTheOthers) {
  ScalingRun run;
  run.update_ms = {1, 50, 2, 70, 3, 60};
  run.resampled = {false, true, false, true, false, true};
  EXPECT_EQ(MedianUpdateMs(run, true), 60.0);
  EXPECT_EQ(MedianUpdateMs(run, false), 2.0);
  run.resampled.assign(6, false);
  EXPECT_EQ(MedianUpdateMs(run, true), 0.0);
}

TEST(DpSlamScaling, QuarterMediansTakeTheFirstAndLastQuarter) {
  ScalingRun run;
  run.update_ms = {5.0, 1.0, 3.0, 3.0, 3.0, 3.0, 9.0, 7.0};
  EXPECT_EQ(QuarterMedianMs(run, false), 1.0);  // {5, 1}: nearest-rank median is the smaller
  EXPECT_EQ(QuarterMedianMs(run, true), 7.0);   // {9, 7}
  run.update_ms = {1.0, 2.0, 3.0};
  EXPECT_EQ(QuarterMedianMs(run, false), 0.0);
}

TEST(DpSlamScaling, BothStoresRunTheSameFilterOverTheSameScans) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  std::vector<ScanInput> scans;
  for (std::size_t i = 0; i < frames.size() && scans.size() < 30; i += 3) {
    scans.push_back({frames[i].scan, frames[i].odom, drive.laser_mount});
  }
  DpSlamOptions options;
  options.particles = 99;  // replaced by the run's count
  const ScalingRun shared = MeasureScaling(MapStore::kAncestryGrid, 5, options, 4, scans);
  const ScalingRun copies = MeasureScaling(MapStore::kMapCopy, 5, options, 4, scans);
  for (const ScalingRun* run : {&shared, &copies}) {
    EXPECT_EQ(run->particles, 5);
    EXPECT_EQ(run->update_ms.size(), scans.size());
    EXPECT_EQ(run->trajectory.size(), scans.size());
    EXPECT_GT(run->entries, 0u);
    EXPECT_GE(run->peak_bytes, run->final_bytes);
    EXPECT_GT(run->final_bytes, 0u);
  }
  EXPECT_TRUE(IdenticalTrajectories(shared.trajectory, copies.trajectory));
  EXPECT_EQ(copies.resamplings, shared.resamplings);
  EXPECT_EQ(copies.nodes, 5u);   // the copy store keeps the particles only
  EXPECT_LE(shared.nodes, 9u);   // the ancestry tree stays minimal: at most 2P - 1
  // A particle's dense map holds at most the entries of its lineage's nodes in the shared grid, so
  // five of them at most five times the grid's. (Which store counts more depends on how much of
  // its ancestors' ground a lineage sees again: the shared grid counts such a cell once per node.)
  EXPECT_LE(copies.entries, 5 * shared.entries);
  for (const ScalingRun* run : {&shared, &copies}) {
    ASSERT_EQ(run->resampled.size(), scans.size());
    EXPECT_EQ(static_cast<std::size_t>(std::count(run->resampled.begin(), run->resampled.end(), true)),
              run->resamplings);
  }
  EXPECT_EQ(copies.resampled, shared.resampled);
  EXPECT_EQ(shared.copied_bytes, 0u);
  // The first scan's map is copied into every particle, so at least P maps were copied.
  EXPECT_GE(copies.copied_bytes, 5u * MapCopyGrid::kCellBytes);
  EXPECT_EQ(FormatScalingRow(copies).substr(0, 8), "map_copy");
  EXPECT_EQ(ToString(MapStore::kAncestryGrid), "ancestry");

  Trajectory2D moved = shared.trajectory;
  moved.back().pose.theta += 1e-12;
  EXPECT_FALSE(IdenticalTrajectories(shared.trajectory, moved));
  moved.pop_back();
  EXPECT_FALSE(IdenticalTrajectories(shared.trajectory, moved));
}

}  // namespace
}  // namespace sar_slam::core
