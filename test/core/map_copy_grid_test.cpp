#include "sar_slam/core/dpslam/map_copy_grid.h"

#include "sar_slam/core/dpslam/ancestry_grid.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"
#include "sar_slam/core/sim/drive.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>

namespace sar_slam::core {
namespace {

TEST(MapCopyGrid, ChildStartsAsACopyAndWritesStayPrivate) {
  MapCopyGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  grid.Write(root, {3, -2}, {1.0f, 0.0f});
  grid.Write(root, {-7, 5}, {2.0f, 1.0f});
  const NodeId left = grid.AddChild(root), right = grid.AddChild(root);
  EXPECT_EQ(grid.entry_count(), 6u);  // two cells in each of three maps
  grid.Write(left, {3, -2}, {5.0f, 2.0f});
  grid.Write(left, {200, 0}, {1.0f, 1.0f});  // grows left's map only
  const auto v_left = grid.MakeView(left), v_right = grid.MakeView(right), v_root = grid.MakeView(root);
  EXPECT_EQ(*grid.Find(v_left, {3, -2}), (CellEvidence{5.0f, 2.0f}));
  EXPECT_EQ(*grid.Find(v_left, {-7, 5}), (CellEvidence{2.0f, 1.0f}));
  EXPECT_EQ(*grid.Find(v_right, {3, -2}), (CellEvidence{1.0f, 0.0f}));  // the sibling's write is invisible
  EXPECT_EQ(grid.Find(v_right, {200, 0}), nullptr);
  EXPECT_EQ(*grid.Find(v_root, {3, -2}), (CellEvidence{1.0f, 0.0f}));
  EXPECT_EQ(grid.Find(v_root, {4, -2}), nullptr);  // inside the dense box, never written
  EXPECT_EQ(grid.entry_count(), 7u);
  // The root's dense map is [cell - 64, cell + 65) on both axes around its first write (it already
  // holds (-7, 5)): 129 x 129 cells, copied twice.
  EXPECT_EQ(grid.copied_cells(), 2u * 129u * 129u);
  EXPECT_EQ(grid.CheckInvariants(), "");
}

TEST(MapCopyGrid, RejectsWritesToParentsAndBadPrunes) {
  MapCopyGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  const NodeId child = grid.AddChild(root);
  EXPECT_THROW(grid.Write(root, {0, 0}, {1.0f, 0.0f}), std::invalid_argument);
  EXPECT_THROW(grid.AddChild(77), std::invalid_argument);
  EXPECT_THROW(grid.Prune({root}), std::invalid_argument);          // not a leaf
  EXPECT_THROW(grid.Prune({child, child}), std::invalid_argument);  // twice
  EXPECT_THROW(grid.Prune({77}), std::invalid_argument);            // not a node
  EXPECT_THROW(MapCopyGrid(0.0), std::invalid_argument);
}

TEST(MapCopyGrid, PruneKeepsOnlyTheParticlesAndTheirMaps) {
  MapCopyGrid grid(0.05);
  const NodeId root = grid.AddRoot();
  grid.Write(root, {0, 0}, {1.0f, 0.0f});
  const NodeId a = grid.AddChild(root), b = grid.AddChild(root);
  grid.Write(b, {1, 0}, {1.0f, 1.0f});
  const std::size_t before = grid.MemoryBytes();
  EXPECT_EQ(grid.Prune({a}), std::vector<NodeId>{a});
  EXPECT_EQ(grid.node_count(), 1u);
  EXPECT_EQ(grid.entry_count(), 1u);
  EXPECT_EQ(grid.parent(a), kNoNode);
  EXPECT_LT(grid.MemoryBytes(), before / 2);  // two of the three dense maps released
  EXPECT_EQ(*grid.Find(grid.MakeView(a), {0, 0}), (CellEvidence{1.0f, 0.0f}));
  EXPECT_EQ(grid.CheckInvariants(), "");
}

// The two stores driven through the same random resampling history (writes, draws with duplicates,
// steps without resampling, prunes) must show every particle the same evidence in every cell, and
// report the same bounds: the baseline differs from DP-SLAM's store in cost only.
TEST(MapCopyGrid, RandomHistoriesMatchTheAncestryGridCellForCell) {
  std::mt19937 prng(7);
  for (const int particles : {1, 2, 7, 30}) {
    AncestryGrid shared(0.05);
    MapCopyGrid copies(0.05);
    std::uniform_int_distribution<int> pick(0, particles - 1), coord(-90, 90), cells_per_step(0, 12), coin(0, 3);
    std::uniform_real_distribution<float> value(0.0f, 5.0f);
    auto write_random = [&](NodeId s, NodeId c) {
      for (int k = cells_per_step(prng); k > 0; --k) {
        const LatticeCell cell(coord(prng), coord(prng));
        const CellEvidence ev{value(prng), value(prng)};
        shared.Write(s, cell, ev);
        copies.Write(c, cell, ev);
      }
    };
    const NodeId root_s = shared.AddRoot(), root_c = copies.AddRoot();
    write_random(root_s, root_c);
    std::vector<NodeId> ids_s, ids_c;
    for (int i = 0; i < particles; ++i) {
      ids_s.push_back(shared.AddChild(root_s));
      ids_c.push_back(copies.AddChild(root_c));
    }
    ids_s = shared.Prune(ids_s);
    ids_c = copies.Prune(ids_c);
    for (int step = 0; step < 40; ++step) {
      if (coin(prng) != 0) {  // resample three steps in four, as an ESS threshold would
        std::vector<NodeId> next_s, next_c;
        for (int i = 0; i < particles; ++i) {
          const int parent = pick(prng);
          next_s.push_back(shared.AddChild(ids_s[parent]));
          next_c.push_back(copies.AddChild(ids_c[parent]));
        }
        ids_s.swap(next_s);
        ids_c.swap(next_c);
      }
      for (int i = 0; i < particles; ++i) write_random(ids_s[i], ids_c[i]);
      ids_s = shared.Prune(ids_s);
      ids_c = copies.Prune(ids_c);
      ASSERT_EQ(copies.CheckInvariants(), "") << "step " << step;
      ASSERT_EQ(copies.node_count(), static_cast<std::size_t>(particles));
      ASSERT_EQ(copies.bounds_min(), shared.bounds_min()) << "step " << step;
      ASSERT_EQ(copies.bounds_size(), shared.bounds_size()) << "step " << step;
      for (int i = 0; i < particles; ++i) {
        const auto view_s = shared.MakeView(ids_s[i]);
        const auto view_c = copies.MakeView(ids_c[i]);
        for (int x = -95; x <= 95; ++x) {
          for (int y = -95; y <= 95; ++y) {
            const CellEvidence* s = shared.Find(view_s, {x, y});
            const CellEvidence* c = copies.Find(view_c, {x, y});
            ASSERT_EQ(s == nullptr, c == nullptr)
                << "particle " << i << " cell (" << x << ", " << y << "), step " << step;
            if (s != nullptr) {
              ASSERT_EQ(*s, *c) << "particle " << i << " cell (" << x << ", " << y << "), step " << step;
            }
          }
        }
      }
    }
  }
}

// Same seed, same scans: the filter over either store draws the same samples, matches and weights
// against the same evidence, and resamples identically, so trajectory and map are equal bit for bit.
// This is what makes bench/dpslam_scaling.sh compare the stores' cost and nothing else. With the
// climb from the prediction, the shared store also climbs and weighs once for copies of one
// particle, which the copying store cannot tell apart: the results must still be the same.
TEST(MapCopyGrid, FilterOverEitherStoreGivesTheIdenticalTrajectoryAndMap) {
  const DemoScenario demo = OfficeLoopDemo();
  DriveOptions drive;
  drive.drift.scale_error = 0.03;
  drive.drift.heading_bias_per_metre = 0.035;
  drive.seed = 3;
  std::vector<DriveFrame> frames = DriveWaypoints(demo.world, demo.start, demo.waypoints, 10.0, drive);
  frames.resize(std::min<std::size_t>(frames.size(), 150));
  // The top of the climb (the default), or a draw around it climbed from a motion sample or from
  // the prediction (copies of one particle then share it).
  const std::pair<bool, bool> proposals[] = {{false, false}, {true, false}, {true, true}};
  for (const auto& [sample_posterior, from_prediction] : proposals) {
    SCOPED_TRACE(!sample_posterior ? "the top" : from_prediction ? "a draw, climbed from the prediction"
                                                                 : "a draw, climbed from a motion sample");
    DpSlamOptions options;
    options.particles = 6;
    options.matcher.sample_posterior = sample_posterior;
    options.matcher.climb_from_prediction = from_prediction;
    DpSlamFilter shared(options, 11);
    MapCopyDpSlamFilter copies(options, 11);
    for (std::size_t i = 0; i < frames.size(); i += 3) {
      shared.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
      copies.AddScan(frames[i].scan, frames[i].odom, drive.laser_mount);
    }
    ASSERT_GT(shared.resamplings(), 0u) << "the drive must exercise resampling (AddChild copies)";
    // The shared store inserts a scan once for copies of one particle; the copying store cannot.
    EXPECT_GT(shared.shared_insertions(), 0u);
    EXPECT_EQ(copies.shared_insertions(), 0u);
    if (from_prediction) {
      EXPECT_GT(shared.shared_proposals(), 0u);
    } else {
      EXPECT_EQ(shared.shared_proposals(), 0u);
    }
    EXPECT_EQ(copies.shared_proposals(), 0u);
    EXPECT_EQ(copies.resamplings(), shared.resamplings());
    const Trajectory2D ts = shared.BestTrajectory(), tc = copies.BestTrajectory();
    ASSERT_EQ(tc.size(), ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i) {
      EXPECT_EQ(tc[i].stamp, ts[i].stamp) << "scan " << i;
      EXPECT_EQ(tc[i].pose.x, ts[i].pose.x) << "scan " << i;
      EXPECT_EQ(tc[i].pose.y, ts[i].pose.y) << "scan " << i;
      EXPECT_EQ(tc[i].pose.theta, ts[i].pose.theta) << "scan " << i;
    }
    const std::vector<WeightedPose> ps = shared.Particles(), pc = copies.Particles();
    ASSERT_EQ(pc.size(), ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(pc[i].weight, ps[i].weight) << "particle " << i;
    const MapData ms = shared.BestMap(), mc = copies.BestMap();
    EXPECT_EQ(mc.width, ms.width);
    EXPECT_EQ(mc.height, ms.height);
    EXPECT_EQ(mc.origin, ms.origin);
    EXPECT_TRUE(mc.cells == ms.cells);
    EXPECT_EQ(copies.grid().node_count(), static_cast<std::size_t>(options.particles));
    EXPECT_EQ(copies.grid().CheckInvariants(), "");
  }
}

}  // namespace
}  // namespace sar_slam::core
