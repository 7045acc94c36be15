#include "sar_slam/core/dpslam/ancestry_grid.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace sar_slam::core {
namespace {

using CellMap = std::map<std::pair<int, int>, CellEvidence>;

TEST(AncestryGrid, ParticleSeesItsNearestAncestorsEntry) {
  AncestryGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  const LatticeCell a(3, -2), b(-7, 5);
  grid.Write(root, a, {1.0f, 0.0f});
  grid.Write(root, b, {2.0f, 1.0f});
  const NodeId left = grid.AddChild(root), right = grid.AddChild(root);
  grid.Write(left, a, {5.0f, 2.0f});  // left overrides a; right still sees the root's
  const NodeId leftleft = grid.AddChild(left);
  const auto v_ll = grid.MakeView(leftleft), v_r = grid.MakeView(right), v_root = grid.MakeView(root);
  ASSERT_NE(grid.Find(v_ll, a), nullptr);
  EXPECT_EQ(*grid.Find(v_ll, a), (CellEvidence{5.0f, 2.0f}));  // from left, its parent
  EXPECT_EQ(*grid.Find(v_ll, b), (CellEvidence{2.0f, 1.0f}));  // from the root, two up
  EXPECT_EQ(*grid.Find(v_r, a), (CellEvidence{1.0f, 0.0f}));   // a sibling's entry is invisible
  EXPECT_EQ(grid.Find(v_r, LatticeCell(100, 100)), nullptr);   // never observed
  EXPECT_EQ(*grid.Find(v_root, a), (CellEvidence{1.0f, 0.0f}));
  EXPECT_EQ(grid.entry_count(), 3u);
  EXPECT_EQ(grid.CheckInvariants(), "");
}

TEST(AncestryGrid, PruneRemovesDeadLineagesAndTheirEntries) {
  AncestryGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  grid.Write(root, {0, 0}, {1.0f, 0.0f});
  const NodeId a = grid.AddChild(root), b = grid.AddChild(root);
  grid.Write(a, {1, 0}, {1.0f, 1.0f});
  grid.Write(b, {2, 0}, {1.0f, 1.0f});
  grid.Write(b, {0, 0}, {3.0f, 0.0f});
  // Only a survives: b and its two entries go; root is left with one child and merges with a.
  const std::vector<NodeId> after = grid.Prune({a});
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(grid.node_count(), 1u);
  EXPECT_EQ(grid.entry_count(), 2u);
  const auto view = grid.MakeView(after[0]);
  EXPECT_EQ(*grid.Find(view, {0, 0}), (CellEvidence{1.0f, 0.0f}));
  EXPECT_EQ(*grid.Find(view, {1, 0}), (CellEvidence{1.0f, 1.0f}));
  EXPECT_EQ(grid.Find(view, {2, 0}), nullptr);
  EXPECT_EQ(grid.CheckInvariants(), "");
}

TEST(AncestryGrid, MergeKeepsTheChildsNewerEntryWhicheverWayItMoves) {
  for (const int parent_cells : {1, 10}) {  // child's list smaller, then larger, than the parent's
    AncestryGrid grid(0.1);
    const NodeId root = grid.AddRoot();
    for (int i = 0; i < parent_cells; ++i) grid.Write(root, {i, 0}, {1.0f, 0.0f});
    const NodeId child = grid.AddChild(root);
    for (int i = 0; i < 5; ++i) grid.Write(child, {i, 0}, {9.0f, 9.0f});
    const NodeId survivor = grid.Prune({child})[0];
    const auto view = grid.MakeView(survivor);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(*grid.Find(view, {i, 0}), (CellEvidence{9.0f, 9.0f})) << i;
    for (int i = 5; i < parent_cells; ++i) EXPECT_EQ(*grid.Find(view, {i, 0}), (CellEvidence{1.0f, 0.0f})) << i;
    EXPECT_EQ(grid.entry_count(), static_cast<std::size_t>(std::max(parent_cells, 5)));
    EXPECT_EQ(grid.CheckInvariants(), "");
  }
}

TEST(AncestryGrid, RejectsBadPruneArguments) {
  AncestryGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  const NodeId a = grid.AddChild(root);
  EXPECT_THROW(grid.Prune({a, a}), std::invalid_argument);
  EXPECT_THROW(grid.Prune({root}), std::invalid_argument);  // not a leaf
  EXPECT_THROW(grid.Prune({77}), std::invalid_argument);
  EXPECT_THROW(grid.AddChild(77), std::invalid_argument);
  EXPECT_THROW(AncestryGrid(0.0), std::invalid_argument);
}

// The reference: every particle carries a full private copy of its map (what DP-SLAM avoids).
// Random resampling sequences must leave every particle seeing exactly its own copy, and the tree
// minimal, at every step.
TEST(AncestryGrid, RandomResamplingMatchesPrivateMapsAndStaysMinimal) {
  std::mt19937 prng(42);
  for (const int particles : {1, 2, 7, 30}) {
    AncestryGrid grid(0.05);
    std::vector<NodeId> ids;
    std::vector<CellMap> maps;
    const NodeId root = grid.AddRoot();
    for (int i = 0; i < particles; ++i) {
      ids.push_back(grid.AddChild(root));
      maps.emplace_back();
    }
    ids = grid.Prune(ids);
    std::uniform_int_distribution<int> pick(0, particles - 1), coord(-20, 20), cells_per_step(0, 12);
    std::uniform_real_distribution<float> value(0.0f, 5.0f);
    for (int step = 0; step < 60; ++step) {
      // Resample: each new particle descends from a random old one (duplicates allowed), then writes.
      std::vector<NodeId> next_ids;
      std::vector<CellMap> next_maps;
      for (int i = 0; i < particles; ++i) {
        const int parent = pick(prng);
        next_ids.push_back(grid.AddChild(ids[parent]));
        next_maps.push_back(maps[parent]);
        for (int k = cells_per_step(prng); k > 0; --k) {
          const LatticeCell cell(coord(prng), coord(prng));
          const CellEvidence ev{value(prng), value(prng)};
          grid.Write(next_ids.back(), cell, ev);
          next_maps.back()[{cell.x(), cell.y()}] = ev;
        }
      }
      ids = grid.Prune(next_ids);
      maps = next_maps;
      ASSERT_EQ(grid.CheckInvariants(), "") << "step " << step;
      // Minimal: P leaves, at most 2P - 1 nodes, every internal node branches.
      ASSERT_LE(grid.node_count(), static_cast<std::size_t>(2 * particles - 1)) << "step " << step;
      for (NodeId id : ids) ASSERT_EQ(grid.children(id), 0u);
      for (int i = 0; i < particles; ++i) {
        const auto view = grid.MakeView(ids[i]);
        for (int x = -20; x <= 20; ++x) {
          for (int y = -20; y <= 20; ++y) {
            const CellEvidence* seen = grid.Find(view, {x, y});
            const auto it = maps[i].find({x, y});
            if (it == maps[i].end()) {
              ASSERT_EQ(seen, nullptr) << "particle " << i << " sees a cell it never observed, step " << step;
            } else {
              ASSERT_NE(seen, nullptr) << "particle " << i << " lost cell (" << x << ", " << y << "), step " << step;
              ASSERT_EQ(*seen, it->second) << "particle " << i << " cell (" << x << ", " << y << "), step " << step;
            }
          }
        }
      }
    }
  }
}

// Accumulate adds each particle's increments to what its view showed, as a private map per particle
// would; on 1, 2 or 4 threads the grids are identical, down to the bytes of their state files.
TEST(AncestryGrid, AccumulateAddsToEachViewAndDoesNotDependOnTheThreadCount) {
  constexpr int kParticles = 9;
  std::string first_file;
  for (const int threads : {1, 2, 4}) {
    std::mt19937 prng(3);
    AncestryGrid grid(0.05);
    std::vector<NodeId> ids;
    std::vector<CellMap> maps(kParticles);
    const NodeId root = grid.AddRoot();
    for (int i = 0; i < kParticles; ++i) ids.push_back(grid.AddChild(root));
    ids = grid.Prune(ids);
    std::uniform_int_distribution<int> pick(0, kParticles - 1), coord(-40, 40), cells_per_step(0, 60);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (int step = 0; step < 40; ++step) {
      std::vector<NodeId> next_ids;
      std::vector<CellMap> next_maps;
      std::vector<AncestryGrid::View> views;
      std::vector<CellIncrements> increments(kParticles);
      for (int i = 0; i < kParticles; ++i) {
        // Every other step without resampling: the particles keep their leaves.
        const int parent = step % 2 == 0 ? pick(prng) : i;
        next_ids.push_back(step % 2 == 0 ? grid.AddChild(ids[parent]) : ids[i]);
        next_maps.push_back(maps[parent]);
      }
      for (int i = 0; i < kParticles; ++i) {
        views.push_back(grid.MakeView(next_ids[i]));
        CellMap added;
        for (int k = cells_per_step(prng); k > 0; --k) added[{coord(prng), coord(prng)}] = {value(prng), value(prng)};
        for (const auto& [cell, delta] : added) {
          increments[i].Add(LatticeCell(cell.first, cell.second), delta);
          CellEvidence& e = next_maps[i][cell];
          e.distance += delta.distance;
          e.stops += delta.stops;
        }
      }
      grid.Accumulate(views, increments, threads);
      ids = grid.Prune(next_ids);
      maps = next_maps;
      ASSERT_EQ(grid.CheckInvariants(), "") << "step " << step;
      for (int i = 0; i < kParticles; ++i) {
        const auto view = grid.MakeView(ids[i]);
        for (const auto& [cell, e] : maps[i]) {
          const CellEvidence* seen = grid.Find(view, {cell.first, cell.second});
          ASSERT_NE(seen, nullptr) << "particle " << i << ", step " << step;
          ASSERT_FLOAT_EQ(seen->distance, e.distance) << "particle " << i << ", step " << step;
          ASSERT_FLOAT_EQ(seen->stops, e.stops) << "particle " << i << ", step " << step;
        }
      }
    }
    EXPECT_THROW(grid.Accumulate({grid.MakeView(ids[0]), grid.MakeView(ids[0])}, std::vector<CellIncrements>(2), threads),
                 std::invalid_argument);
    std::stringstream file;
    BinaryWriter out(file);
    grid.Save(out);
    if (threads == 1) {
      first_file = file.str();
    } else {
      EXPECT_EQ(file.str(), first_file) << threads << " threads";
    }
  }
}

// The filter prunes between resampling and insertion, so that a lineage left with one child takes
// the scan in place. That must see what pruning after the insertion sees, particle for particle.
TEST(AncestryGrid, PruningBeforeTheInsertionSeesWhatPruningAfterItSees) {
  constexpr int kParticles = 7;
  std::mt19937 prng(11);
  AncestryGrid before(0.05), after(0.05);
  std::vector<NodeId> ids_before, ids_after;
  const NodeId root_before = before.AddRoot(), root_after = after.AddRoot();
  for (int i = 0; i < kParticles; ++i) {
    ids_before.push_back(before.AddChild(root_before));
    ids_after.push_back(after.AddChild(root_after));
  }
  ids_before = before.Prune(ids_before);
  ids_after = after.Prune(ids_after);
  std::uniform_int_distribution<int> pick(0, kParticles - 1), coord(-20, 20), cells_per_step(0, 40);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  std::size_t merged_in_place = 0;
  for (int step = 0; step < 60; ++step) {
    std::vector<CellIncrements> increments(kParticles);
    std::vector<NodeId> next_before, next_after;
    for (int i = 0; i < kParticles; ++i) {
      const int parent = step % 3 != 2 ? pick(prng) : i;  // two steps in three resample
      next_before.push_back(step % 3 != 2 ? before.AddChild(ids_before[parent]) : ids_before[i]);
      next_after.push_back(step % 3 != 2 ? after.AddChild(ids_after[parent]) : ids_after[i]);
      std::map<std::pair<int, int>, CellEvidence> added;
      for (int k = cells_per_step(prng); k > 0; --k) added[{coord(prng), coord(prng)}] = {value(prng), value(prng)};
      for (const auto& [cell, delta] : added) increments[i].Add(LatticeCell(cell.first, cell.second), delta);
    }
    // Prune first, then the scan (the filter's order) ...
    const std::vector<NodeId> drawn = next_before;
    next_before = before.Prune(next_before);
    for (int i = 0; i < kParticles; ++i) merged_in_place += next_before[i] != drawn[i] ? 1 : 0;
    std::vector<AncestryGrid::View> views_before, views_after;
    for (NodeId n : next_before) views_before.push_back(before.MakeView(n));
    before.Accumulate(views_before, increments, 2);
    ids_before = next_before;
    // ... against the scan first, then Prune.
    for (NodeId n : next_after) views_after.push_back(after.MakeView(n));
    after.Accumulate(views_after, increments, 2);
    ids_after = after.Prune(next_after);
    ASSERT_EQ(before.CheckInvariants(), "") << "step " << step;
    ASSERT_EQ(before.node_count(), after.node_count()) << "step " << step;
    ASSERT_EQ(before.entry_count(), after.entry_count()) << "step " << step;
    for (int i = 0; i < kParticles; ++i) {
      const auto view_before = before.MakeView(ids_before[i]), view_after = after.MakeView(ids_after[i]);
      for (int x = -20; x <= 20; ++x) {
        for (int y = -20; y <= 20; ++y) {
          const CellEvidence* a = before.Find(view_before, {x, y});
          const CellEvidence* b = after.Find(view_after, {x, y});
          ASSERT_EQ(a == nullptr, b == nullptr) << "particle " << i << ", step " << step;
          if (a != nullptr) {
            ASSERT_EQ(*a, *b) << "particle " << i << ", step " << step;
          }
        }
      }
    }
  }
  EXPECT_GT(merged_in_place, 0u);  // the case the order is for happened
}

// The filter inserts a scan common to all of a node's children (the copies resampling drew from
// one particle) once, into the node. Every particle must see what it sees when each copy takes the
// scan into its own leaf, through any later history, and the grid must hold fewer entries.
TEST(AncestryGrid, AScanSharedThroughTheParentIsWhatEachCopySeesInItsOwnLeaf) {
  constexpr int kParticles = 6;
  std::mt19937 prng(5);
  AncestryGrid shared(0.05), own(0.05);
  std::vector<NodeId> ids_shared, ids_own;
  const NodeId root_shared = shared.AddRoot(), root_own = own.AddRoot();
  for (int i = 0; i < kParticles; ++i) {
    ids_shared.push_back(shared.AddChild(root_shared));
    ids_own.push_back(own.AddChild(root_own));
  }
  ids_shared = shared.Prune(ids_shared);
  ids_own = own.Prune(ids_own);
  std::uniform_int_distribution<int> pick(0, kParticles - 1), coord(-15, 15), cells_per_step(0, 30);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  std::size_t shared_steps = 0;
  for (int step = 0; step < 60; ++step) {
    // Every other step resamples; the copies of one parent then take one scan, the others their own.
    const bool resample = step % 2 == 0;
    std::vector<int> parent(kParticles);
    for (int i = 0; i < kParticles; ++i) parent[i] = resample ? pick(prng) : i;
    std::vector<NodeId> next_shared, next_own;
    for (int i = 0; i < kParticles; ++i) {
      next_shared.push_back(resample ? shared.AddChild(ids_shared[parent[i]]) : ids_shared[i]);
      next_own.push_back(resample ? own.AddChild(ids_own[parent[i]]) : ids_own[i]);
    }
    next_shared = shared.Prune(next_shared);
    next_own = own.Prune(next_own);
    std::map<int, CellIncrements> by_parent;  // one scan per parent: its copies share a pose
    for (int i = 0; i < kParticles; ++i) {
      if (by_parent.count(parent[i]) != 0) continue;
      CellMap added;
      for (int k = cells_per_step(prng); k > 0; --k) added[{coord(prng), coord(prng)}] = {value(prng), value(prng)};
      for (const auto& [cell, delta] : added) by_parent[parent[i]].Add(LatticeCell(cell.first, cell.second), delta);
    }
    std::vector<AncestryGrid::View> views_shared, views_own;
    std::vector<CellIncrements> increments_shared, increments_own;
    std::map<int, int> copies;
    for (int i = 0; i < kParticles; ++i) ++copies[parent[i]];
    std::map<int, bool> inserted;
    for (int i = 0; i < kParticles; ++i) {
      views_own.push_back(own.MakeView(next_own[i]));
      increments_own.push_back(by_parent[parent[i]]);
      if (copies[parent[i]] == 1) {
        views_shared.push_back(shared.MakeView(next_shared[i]));
        increments_shared.push_back(by_parent[parent[i]]);
      } else if (!inserted[parent[i]]) {
        // The copies' common parent: a node whose children are exactly these empty leaves.
        const NodeId up = shared.parent(next_shared[i]);
        ASSERT_EQ(shared.children(up), static_cast<std::size_t>(copies[parent[i]]));
        ASSERT_EQ(shared.cell_count(next_shared[i]), 0u);
        views_shared.push_back(shared.MakeView(up));
        increments_shared.push_back(by_parent[parent[i]]);
        inserted[parent[i]] = true;
        ++shared_steps;
      }
    }
    shared.Accumulate(views_shared, increments_shared, 2);
    own.Accumulate(views_own, increments_own, 2);
    ids_shared = next_shared;
    ids_own = next_own;
    ASSERT_EQ(shared.CheckInvariants(), "") << "step " << step;
    ASSERT_LE(shared.entry_count(), own.entry_count()) << "step " << step;
    for (int i = 0; i < kParticles; ++i) {
      const auto view_shared = shared.MakeView(ids_shared[i]), view_own = own.MakeView(ids_own[i]);
      for (int x = -15; x <= 15; ++x) {
        for (int y = -15; y <= 15; ++y) {
          const CellEvidence* a = shared.Find(view_shared, {x, y});
          const CellEvidence* b = own.Find(view_own, {x, y});
          ASSERT_EQ(a == nullptr, b == nullptr) << "particle " << i << ", step " << step;
          if (a != nullptr) {
            ASSERT_EQ(*a, *b) << "particle " << i << ", step " << step;
          }
        }
      }
    }
  }
  EXPECT_GT(shared_steps, 10u);  // the case happened, often
  EXPECT_LT(shared.entry_count(), own.entry_count());
}

TEST(AncestryGrid, AccumulateRefusesANodeWithItsAncestor) {
  AncestryGrid grid(0.1);
  const NodeId root = grid.AddRoot();
  const NodeId a = grid.AddChild(root), b = grid.AddChild(root);
  const NodeId aa = grid.AddChild(a);
  CellIncrements one;
  one.Add({0, 0}, {1.0f, 0.0f});
  // A node and its grandchild: the grandchild would read what the node writes.
  EXPECT_THROW(grid.Accumulate({grid.MakeView(root), grid.MakeView(aa)}, {one, one}, 1), std::invalid_argument);
  EXPECT_EQ(grid.entry_count(), 0u);
  // Inner nodes with disjoint descendants are fine.
  grid.Accumulate({grid.MakeView(a), grid.MakeView(b)}, {one, one}, 1);
  EXPECT_EQ(grid.entry_count(), 2u);
  EXPECT_EQ(*grid.Find(grid.MakeView(aa), {0, 0}), (CellEvidence{1.0f, 0.0f}));
  EXPECT_EQ(grid.CheckInvariants(), "");
}

TEST(CellIncrementSums, SumsEachCellOnceInFirstTouchOrderInsideAndOutsideTheBox) {
  CellIncrementSums sums;
  for (int scan = 0; scan < 2; ++scan) {  // the second scan must not see the first one's sums
    sums.Reset(LatticeCell(0, 0), LatticeCell(9, 4));
    sums.Add(LatticeCell(3, 2), {0.5f, 0.0f});
    sums.Add(LatticeCell(20, -7), {0.25f, 0.0f});  // outside the box
    sums.Add(LatticeCell(9, 4), {0.1f, 1.0f});     // the box's far corner
    sums.Add(LatticeCell(3, 2), {0.25f, 1.0f});
    sums.Add(LatticeCell(20, -7), {0.5f, 0.0f});
    const CellIncrements built = sums.Build();
    ASSERT_EQ(built.size(), 3u) << "scan " << scan;
    std::map<std::pair<int, int>, CellEvidence> got;
    for (int s = 0; s < CellIncrements::kStripes; ++s) {
      for (const auto& item : built.stripe(s)) got[{item.cell.x(), item.cell.y()}] = item.delta;
    }
    EXPECT_EQ(got.at({3, 2}), (CellEvidence{0.75f, 1.0f}));
    EXPECT_EQ(got.at({20, -7}), (CellEvidence{0.75f, 0.0f}));
    EXPECT_EQ(got.at({9, 4}), (CellEvidence{0.1f, 1.0f}));
    EXPECT_EQ(built.min(), LatticeCell(3, -7));
    EXPECT_EQ(built.max(), LatticeCell(20, 4));
  }
  // A smaller box after a larger one reuses the index: nothing of the old cells survives.
  sums.Reset(LatticeCell(2, 2), LatticeCell(4, 3));
  sums.Add(LatticeCell(3, 2), {1.0f, 0.0f});
  const CellIncrements built = sums.Build();
  ASSERT_EQ(built.size(), 1u);
  EXPECT_EQ(built.stripe(CellIncrements::Stripe(LatticeCell(3, 2)))[0].delta, (CellEvidence{1.0f, 0.0f}));
}

// A saved and loaded grid is the same grid: every particle sees the same evidence everywhere, and
// it goes on identically (the same node ids are handed out next).
// A saved grid of hand-made nodes, in AncestryGrid::Save's layout: each node's parent, child count
// and in-use flag (no cells), then the free list, an empty box and no occupied cell.
struct SavedNode {
  NodeId parent;
  std::uint32_t children;
  bool in_use;
};
std::string SavedGrid(const std::vector<SavedNode>& nodes, const std::vector<NodeId>& free) {
  std::ostringstream file;
  BinaryWriter out(file);
  out.Put(0.05);
  out.Put<std::uint64_t>(nodes.size());
  for (const SavedNode& n : nodes) {
    out.Put(n.parent);
    out.Put(n.children);
    out.Put<std::uint8_t>(n.in_use ? 1 : 0);
    out.Put<std::uint64_t>(0);
  }
  out.Put<std::uint64_t>(free.size());
  for (NodeId id : free) out.Put(id);
  for (int k = 0; k < 4; ++k) out.Put<std::int32_t>(0);
  out.Put<std::uint64_t>(0);
  return file.str();
}

std::string LoadProblem(const std::string& bytes) {
  std::istringstream file(bytes);
  BinaryReader in(file);
  const Result<AncestryGrid> grid = AncestryGrid::Load(in);
  return grid.ok() ? "" : grid.error();
}

// Corrupt states the layout alone does not catch: loaded, they would hand out one node id twice,
// or send a view's walk up the tree round a cycle forever.
TEST(AncestryGrid, LoadRefusesAFreeListOrATreeThatCannotBe) {
  ASSERT_EQ(LoadProblem(SavedGrid({{kNoNode, 0, true}, {kNoNode, 0, false}, {kNoNode, 0, false}}, {1, 2})), "");
  EXPECT_NE(LoadProblem(SavedGrid({{kNoNode, 0, true}, {kNoNode, 0, false}, {kNoNode, 0, false}}, {1, 1}))
                .find("the free list names node 1 twice"),
            std::string::npos);
  EXPECT_NE(LoadProblem(SavedGrid({{kNoNode, 0, true}, {kNoNode, 0, false}, {kNoNode, 0, false}}, {1}))
                .find("free node 2 is missing from the free list"),
            std::string::npos);
  EXPECT_NE(LoadProblem(SavedGrid({{kNoNode, 0, true}, {kNoNode, 0, false}}, {0})).find("which is in use"),
            std::string::npos);
  // Nodes 0 and 1 each the other's parent, each counting its one child: consistent counts, no root.
  EXPECT_NE(LoadProblem(SavedGrid({{1, 1, true}, {0, 1, true}}, {})).find("runs in a cycle"), std::string::npos);
}

TEST(AncestryGrid, SaveAndLoadKeepTreeGridAndIds) {
  std::mt19937 prng(7);
  AncestryGrid grid(0.05);
  std::vector<NodeId> ids;
  const NodeId root = grid.AddRoot();
  for (int i = 0; i < 5; ++i) ids.push_back(grid.AddChild(root));
  ids = grid.Prune(ids);
  std::uniform_int_distribution<int> pick(0, 4), coord(-15, 15);
  for (int step = 0; step < 20; ++step) {
    std::vector<NodeId> next;
    for (int i = 0; i < 5; ++i) {
      next.push_back(grid.AddChild(ids[pick(prng)]));
      for (int k = 0; k < 6; ++k) grid.Write(next.back(), {coord(prng), coord(prng)}, {float(step), float(k)});
    }
    ids = grid.Prune(next);
  }
  std::stringstream file;
  BinaryWriter out(file);
  grid.Save(out);
  BinaryReader in(file);
  Result<AncestryGrid> loaded = AncestryGrid::Load(in);
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const AncestryGrid& copy = loaded.value();
  EXPECT_EQ(copy.CheckInvariants(), "");
  EXPECT_EQ(copy.node_count(), grid.node_count());
  EXPECT_EQ(copy.entry_count(), grid.entry_count());
  for (NodeId id : ids) {
    const auto a = grid.MakeView(id), b = copy.MakeView(id);
    for (int x = -16; x <= 16; ++x) {
      for (int y = -16; y <= 16; ++y) {
        const CellEvidence *ea = grid.Find(a, {x, y}), *eb = copy.Find(b, {x, y});
        ASSERT_EQ(ea == nullptr, eb == nullptr) << x << ", " << y;
        if (ea != nullptr) {
          ASSERT_EQ(*ea, *eb) << x << ", " << y;
        }
      }
    }
  }
  EXPECT_EQ(loaded.value().AddChild(ids[0]), grid.AddChild(ids[0]));

  std::string bytes = file.str();
  for (const std::size_t cut : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1}) {
    std::istringstream truncated(bytes.substr(0, cut));
    BinaryReader r(truncated);
    const Result<AncestryGrid> bad = AncestryGrid::Load(r);
    EXPECT_FALSE(bad.ok()) << "cut at " << cut;
    EXPECT_NE(bad.error().find("truncated"), std::string::npos) << bad.error();
  }
}

}  // namespace
}  // namespace sar_slam::core
