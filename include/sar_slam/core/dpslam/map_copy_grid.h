// The baseline DP-SLAM is measured against (Eliazar & Parr, IJCAI 2003, section 3): a particle
// filter in which every particle owns a full dense copy of its map, so resampling copies one map per
// drawn particle. This is what a naive Rao-Blackwellized grid filter does, and the cost the shared
// ancestry grid (ancestry_grid.h) removes: with P particles over a map of M cells a resampling step
// copies P M cells, where the ancestry grid touches only the B cells each particle observes.
//
// MapCopyGrid has AncestryGrid's interface and, for the way BasicDpSlamFilter uses a store, its
// semantics: a particle sees its own map, which starts as a copy of its parent's taken at AddChild.
// It keeps no ancestry: Prune removes every node that is not a particle (its map has already been
// copied into its children), so after Prune the nodes are exactly the particles, all roots.
// The one difference: a node that has children cannot be written (AncestryGrid would show the
// write to descendants without their own entry; a copy taken at birth cannot).
#pragma once

#include "sar_slam/core/dpslam/ancestry_grid.h"
#include "sar_slam/core/dpslam/dpslam_filter.h"

#include <cstdint>
#include <string>
#include <vector>

namespace sar_slam::core {

class MapCopyGrid {
 public:
  /// A child's map is a copy taken at its birth: a later write to its parent does not reach it.
  static constexpr bool kChildrenSeeWrites = false;

  /// @param resolution  cell size in metres (> 0; throws std::invalid_argument otherwise).
  explicit MapCopyGrid(double resolution);

  double resolution() const { return resolution_; }
  LatticeCell WorldToCell(const Eigen::Vector2d& p) const;

  // ---- the particles --------------------------------------------------------------------------

  /// A new node with an empty map.
  NodeId AddRoot();
  /// A new node whose map is a full copy of `parent`'s (the cost this baseline exists to measure).
  /// @throws std::invalid_argument if `parent` is not a node.
  NodeId AddChild(NodeId parent);
  /// kNoNode once the parent has been pruned.
  NodeId parent(NodeId node) const { return nodes_[node].parent; }
  std::size_t children(NodeId node) const { return nodes_[node].children; }
  bool IsNode(NodeId node) const { return node < nodes_.size() && nodes_[node].in_use; }

  /// Keeps exactly `particles` (distinct leaves) and removes every other node with its map.
  /// @return `particles` unchanged (no merging: nothing is shared).
  /// @throws std::invalid_argument when a particle is not a node, is not a leaf or appears twice.
  std::vector<NodeId> Prune(const std::vector<NodeId>& particles);

  // ---- the maps -------------------------------------------------------------------------------

  /// Sets `node`'s evidence for `cell`, growing its dense map when the cell is outside it.
  /// @throws std::invalid_argument when `node` is not a node or has children.
  void Write(NodeId node, const LatticeCell& cell, const CellEvidence& evidence);

  /// What one particle sees: its own map.
  class View {
   public:
    NodeId leaf() const { return leaf_; }

   private:
    friend class MapCopyGrid;
    NodeId leaf_ = kNoNode;
  };
  View MakeView(NodeId leaf) const;

  /// view.leaf()'s evidence for `cell`, or nullptr when its map never observed the cell. The pointer
  /// is valid until the next Write to that node.
  const CellEvidence* Find(const View& view, const LatticeCell& cell) const;

  /// AncestryGrid::Accumulate's contract: each particle's map gets Find + increment in every cell of
  /// its increments (here: one particle per thread, each writing its own map).
  void Accumulate(const std::vector<View>& views, const std::vector<CellIncrements>& increments, int threads);

  /// The lattice box that holds every entry written so far: cells [min, min + size), grown by the
  /// same rule as AncestryGrid's, so both stores report the same box for the same writes.
  const LatticeCell& bounds_min() const { return min_; }
  const LatticeCell& bounds_size() const { return size_; }

  // ---- statistics and checks ------------------------------------------------------------------

  std::size_t node_count() const { return nodes_.size() - free_.size(); }
  /// Observed cells summed over every node's map.
  std::size_t entry_count() const { return entries_; }
  /// Bytes a dense map holds per cell (its evidence and whether it was observed).
  static constexpr std::size_t kCellBytes = sizeof(CellEvidence) + sizeof(std::uint8_t);
  /// Cells copied by AddChild since construction (dense cells, observed or not).
  std::size_t copied_cells() const { return copied_cells_; }
  /// Bytes held by the nodes and their dense maps.
  std::size_t MemoryBytes() const;
  /// Checks the bookkeeping (entry counts, child counts, maps inside the bounds); "" when it holds,
  /// else the first violation. For tests and debugging.
  std::string CheckInvariants() const;

 private:
  // One particle's map: dense over its own box [min, min + size).
  struct Map {
    LatticeCell min = LatticeCell::Zero();
    LatticeCell size = LatticeCell::Zero();
    std::vector<CellEvidence> evidence;
    std::vector<std::uint8_t> observed;  // 1 where `evidence` holds a written value
    std::size_t entries = 0;
  };
  struct Node {
    NodeId parent = kNoNode;
    std::uint32_t children = 0;
    bool in_use = false;
    Map map;
  };

  NodeId NewNode(NodeId parent);
  void RemoveNode(NodeId node);
  // Sets one cell of a map, growing the map to hold it; true when the cell was not observed before.
  static bool SetCell(Map& map, const LatticeCell& cell, const CellEvidence& evidence);

  double resolution_;
  std::vector<Node> nodes_;
  std::vector<NodeId> free_;
  std::size_t entries_ = 0;
  std::size_t copied_cells_ = 0;
  LatticeCell min_ = LatticeCell::Zero();
  LatticeCell size_ = LatticeCell::Zero();
};

/// The filter over the map-copy store: DP-SLAM's filter with everything but the map store shared,
/// so that a run of both with one seed gives the same trajectory and differs only in cost.
using MapCopyDpSlamFilter = BasicDpSlamFilter<MapCopyGrid>;

}  // namespace sar_slam::core
